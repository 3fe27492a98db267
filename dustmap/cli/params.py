"""``dustmap params``: the shipped parameter sets, and the values of one set."""

from __future__ import annotations

import click

from ..model.params import PARAMETERS, available_params, params_path
from .common import CONTEXT, Command, OneLineUsageError, effective_params, params_options, print_json, require_stdout

__all__ = ["params_cmd"]


def _describe(name: str) -> str:
    from ..io.yamlfile import read_yaml_file
    from ..model.params import ParameterError

    doc = read_yaml_file(params_path(name), "parameter file", ParameterError)
    return " ".join(str(doc.get("description", "")).split())


@click.command("params", cls=Command, context_settings=CONTEXT)
@params_options
@click.option("--list", "list_sets", is_flag=True, help="List the shipped parameter sets by name.")
@click.option("--format", "fmt", type=click.Choice(["table", "json"]), default="table", show_default=True)
def params_cmd(params_path, set_items, r_m, list_sets, fmt):
    """Show a parameter set: every value with its unit and meaning.

    \b
    Examples:
      dustmap params --list
      dustmap params                         # the default set, guettler2010
      dustmap params --set epsilon=0.2 --format json
      dustmap params --params my_set.yaml
    """
    require_stdout()
    if list_sets:
        if params_path or set_items or r_m is not None:
            raise OneLineUsageError("--list takes no other option")
        sets = {name: _describe(name) for name in available_params()}
        if fmt == "json":
            print_json(sets)
        else:
            for name, desc in sets.items():
                click.echo(f"{name}: {desc}")
        return
    p = effective_params(params_path, set_items, r_m)  # --rm validated as the parameter r_m
    values = p.as_dict()
    if fmt == "json":
        print_json({"source": p.source, "parameters": {k: list(v) if isinstance(v, tuple) else v for k, v in values.items()}})
        return
    click.echo(f"parameter set: {p.source}")
    for spec in PARAMETERS:
        v = values[spec.name]
        text = ", ".join(f"{x:g}" for x in v) if isinstance(v, tuple) else (f"{v:g}" if isinstance(v, float) else str(v))
        unit = "" if spec.unit in ("", "1") else f" {spec.unit}"
        click.echo(f"{spec.name:22s} {text}{unit}  -- {spec.doc}")
