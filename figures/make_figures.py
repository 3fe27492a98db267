"""Regenerate the figures in this folder: the eight Fig. 11 panels and the composite.

Run from the repository root::

    python figures/make_figures.py

It writes ``figures/<panel>_<similar|different>.png`` for the eight panels
(e.g. ``pC_different.png``; the size word keeps the names distinct on
case-insensitive file systems, where ``pc.png`` and ``pC.png`` would be the
same file) and ``figures/fig11_all.png``, all with the default settings of
``dustmap map`` (docs/maps.md) at the resolution and dpi below.  The same
pictures come from ``dustmap map --panel NAME`` / ``dustmap map --all``.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
# prefer the checkout this script lives in over any installed dustmap
sys.path.insert(0, str(HERE.parent))

from dustmap.maps import PANEL_ORDER, MapSettings, compute_all, panel_is_different  # noqa: E402
from dustmap import load_params  # noqa: E402

RESOLUTION = 1000
DPI = 150


def panel_filename(panel: str) -> str:
    """``pC`` -> ``pC_different.png``, ``pc`` -> ``pc_similar.png``."""
    return f"{panel}_{'different' if panel_is_different(panel) else 'similar'}.png"


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--outdir", type=Path, default=HERE, help="output folder (default: this folder)")
    ap.add_argument("--resolution", type=int, default=RESOLUTION)
    ap.add_argument("--dpi", type=float, default=DPI)
    args = ap.parse_args(argv)

    from dustmap import plot as plotting

    maps = compute_all(load_params(), MapSettings(resolution=args.resolution))
    args.outdir.mkdir(parents=True, exist_ok=True)
    for name in PANEL_ORDER:
        fig = plotting.panel_figure(dpi=args.dpi)
        plotting.draw_single(fig, maps[name])
        out = args.outdir / panel_filename(name)
        fig.savefig(out, dpi=args.dpi)
        print(f"wrote {out}")
    fig = plotting.composite_figure(dpi=args.dpi)
    plotting.draw_all(fig, maps)
    out = args.outdir / "fig11_all.png"
    fig.savefig(out, dpi=args.dpi)
    print(f"wrote {out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
