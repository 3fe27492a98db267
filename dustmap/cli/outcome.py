"""``dustmap outcome``: one collision in full, with products and equations."""

from __future__ import annotations

import click

from ..model.classify import InputError
from .common import COMMAND_CONTEXT, Command, console, fail, params_options, parse_values, print_json, resolve_params

__all__ = ["outcome_cmd"]


@click.command("outcome", cls=Command, context_settings=COMMAND_CONTEXT)
@params_options
@click.argument("values", nargs=-1, metavar="M1 M2 V PHI1 PHI2")
@click.option(
    "--format",
    "fmt",
    type=click.Choice(["table", "json"]),
    default="table",
    show_default=True,
    help="Output format.",
)
def outcome_cmd(values, params_path, set_items, r_m, fmt):
    """Report a collision in full: type, outcomes, products and equations.

    \b
    M1, M2  masses [g] (either body may be the heavier one)
    V       collision velocity [cm/s]
    PHI1, PHI2  volume filling factors in (0, 1]

    For each possible outcome: its probability, growth colour, the product
    bodies (mass, filling factor), the fragment population (mass, largest
    fragment, power-law index), transferred and eroded mass, and the
    equations of Güttler et al. (2010) used, by their labels.

    \b
    Examples:
      dustmap outcome 1e-3 1 200 0.15 0.64
      dustmap outcome 1 1 50 0.3 0.3 --format json
    """
    parsed = parse_values(values)
    params = resolve_params(params_path, set_items)
    from ..model.outcome import outcome
    from ..io.records import outcome_record

    try:
        o = outcome(*([x] for x in parsed), params=params, r_m=r_m)
    except InputError as exc:
        raise fail(exc) from None
    rec = outcome_record(o, params, 0)
    if fmt == "json":
        print_json(rec)
    else:
        from ..io.tables import render_outcome

        render_outcome(rec, console())
