"""The ``--overlay FILE`` options of ``dustmap map``: collisions of a file drawn over the regime maps.

Not a command: the option decorator and two steps the map command calls --
:func:`load_overlay` before anything is drawn (a bad file is a one-line
error and nothing is written) and :func:`draw_overlay_on` after the maps are
drawn.  The data are :mod:`dustmap.maps.overlay`, the drawing
:mod:`dustmap.plot.overlay`, the inputs :mod:`dustmap.io.collisions`.
"""

from __future__ import annotations

from dataclasses import dataclass

import click

from .common import OneLineUsageError, fail, library_errors

__all__ = ["overlay_options", "LoadedOverlay", "load_overlay", "draw_overlay_on"]


def overlay_options(f):
    """``--overlay FILE``, ``--radius AU``, ``--mass-weighted``, ``--overlay-bins N``."""
    f = click.option("--overlay-bins", "overlay_bins", type=int, default=None, metavar="N",
                     help="With --overlay: bins of the density along each axis (2 ... 1000).  [default: 60]")(f)
    f = click.option("--mass-weighted", is_flag=True,
                     help="With --overlay: multiply each weight by the projectile mass.")(f)
    f = click.option("--radius", "radius", type=float, default=None, metavar="AU",
                     help="With --overlay FILE.hdf5: the radius [AU] whose cell's collisions are drawn.")(f)
    f = click.option("--overlay", "overlay_path", default=None, metavar="FILE",
                     help="Draw the collisions of FILE over each panel of their type as a weighted density "
                          "(CSV/.npz: m1, m2, v, phi1, phi2 and an optional weight; or a DustPy .hdf5 snapshot "
                          "with --radius, weighted by collision rate; docs/dustpy.md).")(f)
    return f


@dataclass(frozen=True)
class LoadedOverlay:
    """The overlay of a file and the text that names it on the figure."""

    overlay: object
    source: str


def load_overlay(overlay_path, radius, mass_weighted, bins, params, r_m, settings) -> LoadedOverlay | None:
    """Read and classify the file of ``--overlay`` (None without it); a one-line error for bad input."""
    if overlay_path is None:
        for name, given in (("--radius", radius is not None), ("--mass-weighted", mass_weighted),
                            ("--overlay-bins", bins is not None)):
            if given:
                raise OneLineUsageError(f"{name} needs --overlay FILE")
        return None
    from ..io.collisions import open_collisions, radius_text, take_overlay
    from ..maps.overlay import check_bins

    try:
        bins = None if bins is None else check_bins(bins)
    except ValueError as exc:
        raise click.ClickException(f"--overlay-bins: {exc}") from None
    try:
        inp = open_collisions(overlay_path, radius, mass_weighted, r_m=r_m, params=params)
        overlay = take_overlay(inp, params, settings, bins)
    except library_errors() as exc:
        raise fail(exc) from None
    except ValueError as exc:  # the weights' sum overflows
        raise click.ClickException(f"{overlay_path}: {exc}") from None
    if not overlay.total > 0:
        raise click.ClickException(f"{overlay_path}: no collisions with a weight > 0")
    where = radius_text(inp)
    what = "mass-weighted " if mass_weighted else ""
    weight = f"{what}collision rate" if inp.kind == "snapshot" else f"{what}weight column or 1 per row"
    return LoadedOverlay(overlay, f"{overlay_path}{' ' + where if where else ''} ({weight})")


def draw_overlay_on(fig, artists: dict, loaded: LoadedOverlay | None, panels) -> dict | None:
    """Draw a loaded overlay onto the figure ``draw_single`` / ``draw_all`` made (nothing without one)."""
    if loaded is None:
        return None
    from ..plot.overlay import overlay_figure

    return overlay_figure(fig, artists, loaded.overlay, panels, source=loaded.source)
