"""The rich tables of ``dustmap classify`` and ``dustmap outcome`` (rendering of records only).

``rich`` is imported inside the functions, so the JSON and CSV paths of the
command line never pay for it.
"""

from __future__ import annotations

from ..model.collision_types import TYPE_DESCRIPTIONS

__all__ = ["render_classification", "render_outcome"]

_GROWTH_STYLE = {"green": "bold green", "yellow": "bold yellow", "red": "bold red"}


def _g(x: float) -> str:
    return f"{x:.6g}"


def _label_text(o: dict) -> str:
    return o["label"] + (" (breakup)" if o.get("variant") == "breakup" else "")


def _growth_markup(growth: str) -> str:
    return f"[{_GROWTH_STYLE[growth]}]{growth}[/]"


def _header(rec: dict, console) -> None:
    from rich.table import Table

    console.print(f"[bold]Collision type {rec['type']}[/]: {TYPE_DESCRIPTIONS[rec['type']]}")
    console.print(f"velocity v = {_g(rec['v'])} cm/s")
    if not rec.get("in_model_domain", True):
        console.print(
            "[yellow]note: outside the model's domain (masses 1e-12..1e2 g, v 1e-4..1e4 cm/s): "
            "the result extrapolates the paper's laws[/]"
        )
    if "support" in rec:
        console.print(_support_text(rec["support"]))
    t = Table()
    t.add_column("body")
    t.add_column("role")
    t.add_column("mass \\[g]", justify="right")
    t.add_column("phi", justify="right")
    for role in sorted(("projectile", "target"), key=lambda r: rec[r]["body"]):
        b = rec[role]
        t.add_row(str(b["body"]), role, _g(b["mass"]), _g(b["phi"]))
    console.print(t)


def render_classification(rec: dict, console) -> None:
    """Print a classification record as rich tables."""
    from rich.table import Table

    _header(rec, console)
    t = Table()
    t.add_column("outcome")
    t.add_column("probability", justify="right")
    t.add_column("growth")
    t.add_column("description")
    for o in rec["outcomes"]:
        t.add_row(_label_text(o), _g(o["probability"]), _growth_markup(o["growth"]), _description(o, rec))
    console.print(t)


def render_outcome(rec: dict, console) -> None:
    """Print an outcome record (with products and equations) as rich tables."""
    from rich.table import Table

    _header(rec, console)
    for o in rec["outcomes"]:
        console.print()
        console.print(f"[bold]{_label_text(o)}[/]: {_description(o, rec)}")
        console.print(f"probability {_g(o['probability'])}, growth {_growth_markup(o['growth'])}")
        t = Table()
        t.add_column("product")
        t.add_column("mass \\[g]", justify="right")
        t.add_column("phi", justify="right")
        t.add_column("largest \\[g]", justify="right")
        t.add_column("index", justify="right")
        total = 0.0
        for prod in o["products"]:
            total += prod["mass"]
            if prod["kind"] == "aggregate":
                t.add_row(prod["role"].replace("_", " "), _g(prod["mass"]), _g(prod["phi"]), "", "")
            else:
                t.add_row("fragments", _g(prod["mass"]), _g(prod["phi"]), _g(prod["largest"]), _g(prod["index"]))
        t.add_section()
        t.add_row("total", _g(total), "", "", "")
        console.print(t)
        console.print(
            f"mass transferred {_g(o['mass_transferred'])} g, eroded {_g(o['mass_eroded'])} g; "
            f"target mass change {_g(o['target_mass_change'])} g"
        )
        console.print("equations: " + ", ".join(o["equations"]))


def _description(o: dict, rec: dict) -> str:
    if o.get("variant") != "breakup":
        return o["description"]
    return f"{o['description']}; the {o['breaks']} breaks in two (P_frag)"



def _support_text(s: dict) -> str:
    """The experiment-support line (docs/maps.md Sect. 9)."""
    if s["experiment"] is None:
        return f"support: no Table 1 experiment on panel {s['panel']} (not backed by experiment)"
    if s["distance_dex"] == 0:
        return f"support: inside the box of experiment {s['experiment']} (Table 1, panel {s['panel']})"
    return (
        f"support: {s['distance_dex']:.3g} dex from the nearest experiment box, experiment {s['experiment']} "
        f"(Table 1, panel {s['panel']}; distance in the log10 v - log10 m_p plane)"
    )
