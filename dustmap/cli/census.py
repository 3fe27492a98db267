"""``dustmap census FILE``: the weighted share of a file's collisions per type, per outcome and per growth colour.

FILE is a table of collisions (CSV or .npz: m1, m2, v, phi1, phi2 and an
optional weight column) or a DustPy snapshot (.hdf5) with ``--radius``, whose
collisions are weighted by their collision rates (:mod:`dustmap.io.collisions`).
The census itself is :class:`dustmap.maps.census.Census`.  Output: tables
(default) or one JSON document (``--format json`` or ``-o FILE.json``, written
through :class:`~dustmap.io.atomic.AtomicOutput`) whose meta is
``dustmap-census/1`` (docs/cli.md).
"""

from __future__ import annotations

import click

from .common import (CONTEXT, Command, OneLineUsageError, console, echo_wrote, effective_params, fail, library_errors,
                     output_is_input, params_options)

__all__ = ["census_cmd", "census_document"]


@click.command("census", cls=Command, short_help="Weighted share of a file's collisions per type, outcome and growth colour.",
               context_settings=CONTEXT)
@click.argument("source", metavar="FILE")
@params_options
@click.option("--radius", "radius", type=float, default=None, metavar="AU",
              help="For a DustPy snapshot (.hdf5): the radius [AU] whose cell's collisions are counted.")
@click.option("--mass-weighted", is_flag=True,
              help="Multiply each weight by the projectile mass (a snapshot: the projectile mass rate).")
@click.option("--format", "fmt", type=click.Choice(["table", "json"]), default=None,
              help="Output format.  [default: table, or json for -o FILE.json]")
@click.option("-o", "--output", metavar="FILE.json", default=None, help="Write the JSON document to FILE.json.")
def census_cmd(source, params_path, set_items, r_m, radius, mass_weighted, fmt, output):
    """Where a file's collisions fall on the maps: the weighted share per
    collision type, per outcome and per growth colour of the target.

    \b
    FILE  a CSV or .npz of collisions (columns m1, m2, v, phi1, phi2 and an
          optional weight; without it each row weighs 1), or a DustPy
          snapshot (.hdf5) with --radius: its pairs weighted by their
          collision rate kernel x n_j x n_i [cm^-2 s^-1]

    \b
    Examples:
      dustmap census data0012.hdf5 --radius 1
      dustmap census data0012.hdf5 --radius 1 --mass-weighted -o census.json
      dustmap census collisions.csv --format json
    """
    if output is not None:
        if fmt == "table":
            raise OneLineUsageError("-o writes the JSON document; --format table is for the terminal")
        if not output.lower().endswith(".json"):
            raise click.ClickException(f"{output}: the census is written as JSON; use a .json output name")
        if output_is_input(source, output):
            raise click.ClickException(f"{output}: is the input file; write the census to another file")
        fmt = "json"
    params = effective_params(params_path, set_items, r_m)
    doc = _census(source, radius, mass_weighted, params, r_m)
    if output is not None:
        _write(output, doc)
        echo_wrote(output)
    elif fmt == "json":
        import json

        click.echo(json.dumps(doc, allow_nan=False, indent=2))
    else:
        _render(doc)


def census_document(inp, census, params, r_m_used) -> dict:
    """The JSON document of a census: meta (dustmap-census/1), input, totals and the shares."""
    from ..io.meta import meta

    doc = meta("census", params)
    doc["input"] = inp.describe()
    doc["r_m"] = float(params.r_m if r_m_used is None else r_m_used)
    doc["collisions"] = census.collisions
    doc["total_weight"] = census.total
    doc.update(census.shares())
    return doc


def _census(source, radius, mass_weighted, params, r_m) -> dict:
    from ..io.collisions import open_collisions, take_census

    try:
        inp = open_collisions(source, radius, mass_weighted, r_m=r_m, params=params)
        return census_document(inp, take_census(inp, params), params, inp.r_m)
    except library_errors() as exc:
        raise fail(exc) from None
    except ValueError as exc:  # no collisions with a weight > 0
        raise click.ClickException(f"{source}: {exc}") from None


def _write(output, doc) -> None:
    import json

    from ..io.atomic import AtomicOutput

    try:
        with AtomicOutput(output) as out:
            out.file.write(json.dumps(doc, allow_nan=False, indent=2) + "\n")
    except OSError as exc:
        raise click.ClickException(f"{output}: cannot write output ({exc.strerror or exc.__class__.__name__})") from None


def _render(doc) -> None:
    from ..io.censustable import render_census

    render_census(doc, console())
