"""The rich tables of ``dustmap census`` (rendering of the census document only; rich is imported inside)."""

from __future__ import annotations

from ..model.collision_types import TYPE_DESCRIPTIONS
from ..model.outcomes import DESCRIPTIONS, GROWTH

__all__ = ["render_census", "percent"]

_GROWTH_STYLE = {"green": "bold green", "yellow": "bold yellow", "red": "bold red"}


def percent(x: float) -> str:
    """A share as percent with three significant digits ("99.2 %", "1.5e-05 %", "0 %")."""
    return "0 %" if x == 0 else f"{100.0 * x:.3g} %"


def _table(title: str, rows, columns) -> object:
    from rich.table import Table

    t = Table(title=title, title_justify="left")
    for name, justify in columns:
        t.add_column(name, justify=justify)
    for r in rows:
        t.add_row(*r)
    return t


def render_census(doc: dict, console) -> None:
    """Print a census document (:func:`dustmap.cli.census.census_document`) as tables, largest shares first."""
    from rich.markup import escape

    inp = doc["input"]
    where = ""
    if inp["kind"] == "snapshot":
        t = "" if inp.get("t_yr") is None else f", t = {inp['t_yr']:.4g} yr"
        where = f" at {inp['r_au']:.4g} AU (cell {inp['cell']}{t})"
    line = lambda text: console.print(text, soft_wrap=True)  # noqa: E731
    line(f"[bold]Census of {escape(inp['file'])}[/]{where}: {doc['collisions']} collisions")
    line(escape(f"weight: {inp['weight']}; total {doc['total_weight']:.6g}"))
    p = doc["params"]
    line(escape(f"parameters: {p['name']}{' with overrides' if p['overrides'] else ''}, r_m = {doc['r_m']:.10g}"))
    by = lambda d: sorted(d.items(), key=lambda kv: -kv[1])  # noqa: E731
    outs = [(k, percent(x), DESCRIPTIONS[k]) for k, x in by(doc["outcomes"]) if x > 0]
    console.print(_table("per outcome", outs, [("outcome", "left"), ("share", "right"), ("description", "left")]))
    types = [(k, percent(x), TYPE_DESCRIPTIONS[k]) for k, x in by(doc["types"]) if x > 0]
    console.print(_table("per collision type (panel)", types, [("type", "left"), ("share", "right"), ("description", "left")]))
    growth = [(f"[{_GROWTH_STYLE[g]}]{g}[/]", percent(doc["growth"][g])) for g in GROWTH]
    console.print(_table("per growth colour", growth, [("target", "left"), ("share", "right")]))
    if "dustpy" in doc:
        d = doc["dustpy"]
        line("DustPy's own channels in the snapshot: " + ", ".join(f"{k} {percent(d[k])}" for k in ("stick", "frag", "bounce")))
