"""`dustmap map`: draw the regime maps of Fig. 11 (one panel or all eight).

A thin shell: parse and check the options, compute the maps with
:mod:`dustmap.maps`, draw them with :mod:`dustmap.plot`, write the file
(:class:`dustmap.io.atomic.AtomicOutput`).
matplotlib is imported only inside the command body, so ``dustmap classify``
and the other commands never load it.

Every error is one line ``Error: ...`` with a non-zero exit status and no
traceback, and nothing is written: the output suffix and folder are checked
and a temporary file is created in the output folder *before* anything is
computed or drawn; the figure is saved into that temporary file and moved
onto the output name only when complete.
"""

from __future__ import annotations

import click

from ..maps.settings import MAX_RESOLUTION, PANEL_ORDER, MapSettings
from .common import CONTEXT, Command, OneLineUsageError, params_options, resolve_params

FORMATS = {".png": "png", ".pdf": "pdf", ".svg": "svg"}
MAX_DPI = 1200
MIN_DPI = 20  # below ~10 dpi FreeType cannot size the fonts
_DEFAULTS = MapSettings()


def _default_output(panel: str | None) -> str:
    return f"dustmap_map_{panel if panel else 'all'}.png"


def _check_output(path_text: str):
    """Check the output's suffix and folder before anything is computed; return (path, format)."""
    from pathlib import Path

    out = Path(path_text)
    fmt = FORMATS.get(out.suffix.lower())
    if fmt is None:
        got = repr(out.suffix) if out.suffix else "(no suffix)"
        raise click.ClickException(f"{out}: unsupported output format {got}; use .png, .pdf or .svg")
    if out.is_dir():
        raise click.ClickException(f"{out}: cannot write output (is a directory)")
    folder = out.parent
    if not folder.is_dir():
        raise click.ClickException(f"{out}: cannot write output (folder {folder} does not exist)")
    return out, fmt


@click.command("map", cls=Command, short_help="Draw the regime maps of Fig. 11: one panel or all eight.", context_settings=CONTEXT)
@params_options
@click.option("--panel", "panel", metavar="NAME", default=None, help=f"Draw one panel: {', '.join(PANEL_ORDER)}.")
@click.option("--all", "all_panels", is_flag=True, help="Draw the eight-panel figure (Fig. 11 layout).")
@click.option(
    "-o",
    "--output",
    metavar="FILE",
    default=None,
    help="Output file; the format follows the suffix (.png, .pdf, .svg). "
    "Default: dustmap_map_<panel>.png or dustmap_map_all.png.",
)
@click.option(
    "--resolution",
    type=int,
    default=_DEFAULTS.resolution,
    show_default=True,
    help=f"Pixels along each axis (2 ... {MAX_RESOLUTION}).",
)
@click.option(
    "--ratio-similar",
    type=float,
    default=_DEFAULTS.ratio_similar,
    show_default=True,
    help="Target/projectile mass ratio held fixed in the similar-sized panels (1 <= ratio <= r_m).",
)
@click.option(
    "--ratio-different",
    type=float,
    default=_DEFAULTS.ratio_different,
    show_default=True,
    help="Target/projectile mass ratio held fixed in the different-sized panels (> r_m).",
)
@click.option(
    "--phi-porous",
    type=float,
    default=_DEFAULTS.phi_porous,
    show_default=True,
    help="Filling factor of a porous body (< phi_c).",
)
@click.option(
    "--phi-compact",
    type=float,
    default=_DEFAULTS.phi_compact,
    show_default=True,
    help="Filling factor of a compact body (phi_c <= phi <= 1).",
)
@click.option("--no-experiments", is_flag=True, help="Do not draw the Table 1 experiment boxes.")
@click.option("--dpi", type=float, default=200.0, show_default=True, help=f"Dots per inch of the output ({MIN_DPI} ... {MAX_DPI}; PDF/SVG: of the embedded image).")
def map_command(panel, all_panels, output, params_path, set_items, r_m, no_experiments, dpi, **held) -> None:
    """Draw the regime maps of Fig. 11 (Güttler et al. 2010).

    Projectile mass (1e-12..1e2 g) against collision velocity (1e-4..1e4
    cm/s), coloured by growth of the target (green: gains mass, yellow:
    neutral, red: loses mass), with outcome labels, threshold lines, striped
    probabilistic regions and the Table 1 experiments.  The held-fixed
    assumptions (target mass ratio, porous/compact filling factors) are
    documented in docs/maps.md.

    \b
    Examples:
      dustmap map --panel pC -o pC.pdf
      dustmap map --all --resolution 600
    """
    _check_options(panel, all_panels, held["resolution"], dpi)
    params = resolve_params(params_path, set_items)
    settings = _settings(params, r_m, **held)
    experiments = None if no_experiments else _experiments()
    out, fmt = _check_output(output or _default_output(panel))
    from ..io.atomic import AtomicOutput

    try:
        with AtomicOutput(out, open_file=False) as target:  # created before anything is computed
            _draw_and_save(panel, params, settings, experiments, target.path, fmt, dpi)
    except OSError as exc:
        raise click.ClickException(f"{out}: cannot write output ({exc.strerror or exc.__class__.__name__})") from None
    except MemoryError:
        raise click.ClickException(f"not enough memory for --resolution {held['resolution']}") from None
    click.echo(f"wrote {out}")


def _check_options(panel, all_panels, resolution: int, dpi: float) -> None:
    if (panel is None) == (not all_panels):
        raise OneLineUsageError("give exactly one of --panel NAME or --all")
    if panel is not None and panel not in PANEL_ORDER:
        raise OneLineUsageError(f"unknown panel '{panel}' (choose from {', '.join(PANEL_ORDER)})")
    if resolution < 2:
        raise click.ClickException(f"--resolution must be >= 2, got {resolution}")
    if resolution > MAX_RESOLUTION:
        raise click.ClickException(f"--resolution must be <= {MAX_RESOLUTION}, got {resolution}")
    if not (MIN_DPI <= dpi <= MAX_DPI):
        raise click.ClickException(f"--dpi must lie in [{MIN_DPI}, {MAX_DPI}], got {dpi:g}")


def _settings(params, r_m, **held) -> MapSettings:
    """The validated MapSettings of the held-fixed options (errors name the option)."""
    from ..maps.settings import validate_settings

    settings = MapSettings(r_m=r_m, **held)
    try:
        validate_settings(settings, params)
    except ValueError as exc:
        raise click.ClickException(_option_names(str(exc))) from None
    return settings


def _experiments():
    from ..maps.experiments import ExperimentsError, load_experiments

    try:
        return load_experiments()
    except ExperimentsError as exc:
        raise click.ClickException(str(exc)) from None


def _option_names(msg: str) -> str:
    """Name the command-line options in settings errors."""
    for name in ("ratio_similar", "ratio_different", "phi_porous", "phi_compact"):
        msg = msg.replace(name, "--" + name.replace("_", "-"))
    if msg.startswith("r_m "):
        msg = "--rm" + msg[3:]
    return msg


def _draw_and_save(panel, params, settings, experiments, path: str, fmt: str, dpi: float) -> None:
    from .. import plot as plotting
    from ..maps.grid import compute_all, compute_panel

    if panel is not None:
        fig = plotting.panel_figure(dpi=dpi)
        plotting.draw_single(fig, compute_panel(panel, params, settings), experiments)
    else:
        fig = plotting.composite_figure(dpi=dpi)
        plotting.draw_all(fig, compute_all(params, settings), experiments)
    fig.savefig(path, format=fmt, dpi=dpi, metadata=plotting.save_metadata(fmt))
