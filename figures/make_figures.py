"""Regenerate the map figures in this folder: the eight Fig. 11 panels, the composite and Fig. 10.

Run from the repository root::

    python figures/make_figures.py

It writes ``figures/<panel>_<similar|different>.png`` for the eight panels
(e.g. ``pC_different.png``; the size word keeps the names distinct on
case-insensitive file systems, where ``pc.png`` and ``pC.png`` would be the
same file), ``figures/fig11_all.png`` and ``figures/fig10_types.png``, all
with the default settings of ``dustmap map`` (docs/maps.md): the exact
geometry drawn as vector paths, rendered at the dpi below.  The same
pictures come from ``dustmap map --panel NAME``, ``dustmap map --all`` and
``dustmap map --types``.  (``figures/speed_accuracy.png`` is written by
``python benchmarks/run.py``.)  The output is byte-identical on a second run
with the same matplotlib.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
# prefer the checkout this script lives in over any installed dustmap
sys.path.insert(0, str(HERE.parent))

from dustmap import load_params  # noqa: E402
from dustmap.maps import PANEL_ORDER, exact_all, panel_is_different  # noqa: E402

DPI = 150


def panel_filename(panel: str) -> str:
    """``pC`` -> ``pC_different.png``, ``pc`` -> ``pc_similar.png``."""
    return f"{panel}_{'different' if panel_is_different(panel) else 'similar'}.png"


def _save(fig, out: Path, dpi: float) -> None:
    from dustmap.plot import save_metadata

    fig.savefig(out, dpi=dpi, metadata=save_metadata("png"))
    print(f"wrote {out}")


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--outdir", type=Path, default=HERE, help="output folder (default: this folder)")
    ap.add_argument("--dpi", type=float, default=DPI)
    args = ap.parse_args(argv)

    from dustmap import plot as plotting

    params = load_params()
    maps = exact_all(params)
    args.outdir.mkdir(parents=True, exist_ok=True)
    for name in PANEL_ORDER:
        fig = plotting.panel_figure(dpi=args.dpi)
        plotting.draw_single(fig, maps[name])
        _save(fig, args.outdir / panel_filename(name), args.dpi)
    fig = plotting.composite_figure(dpi=args.dpi)
    plotting.draw_all(fig, maps)
    _save(fig, args.outdir / "fig11_all.png", args.dpi)
    fig = plotting.types_figure(dpi=args.dpi)
    plotting.draw_types(fig, params)
    _save(fig, args.outdir / "fig10_types.png", args.dpi)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
