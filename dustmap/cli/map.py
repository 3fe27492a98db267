"""`dustmap map`: draw the regime maps of Fig. 11 (one panel or all eight) or the types of Fig. 10.

A thin shell: parse and check the options, compute the maps with
:mod:`dustmap.maps` (the exact geometry, :func:`dustmap.maps.exact_panel`;
the pixel raster with ``--raster``), draw them with :mod:`dustmap.plot`,
write the file(s) (:class:`dustmap.io.atomic.AtomicOutput`).  matplotlib is
imported only inside the command body, so ``dustmap classify`` and the other
commands never load it.

Every error is one line ``Error: ...`` with a non-zero exit status and no
traceback, and nothing is written: the output suffixes and folders are
checked and temporary files are created in the output folders *before*
anything is computed or drawn; the figure (and the ``--boundaries``
document) are written into those temporary files and moved onto the output
names only when both are complete.
"""

from __future__ import annotations

import io
import os
import stat
from contextlib import ExitStack
from pathlib import Path
from typing import NamedTuple

import click

from ..maps.settings import MAX_RESOLUTION, PANEL_ORDER, MapSettings
from .common import CONTEXT, Command, OneLineUsageError, echo_wrote, params_options, resolve_params
from .overlay import draw_overlay_on, load_overlay, overlay_options

FORMATS = {".png": "png", ".pdf": "pdf", ".svg": "svg"}
MAX_DPI = 1200
MIN_DPI = 20  # below ~10 dpi FreeType cannot size the fonts
_DEFAULTS = MapSettings()


class Drawing(NamedTuple):
    """What to draw besides the panel(s): the method and the extra layers."""

    raster: bool = False
    support: bool = False
    types: bool = False
    overlay: object = None  # a LoadedOverlay of --overlay FILE (dustmap.cli.overlay), or None


def _default_output(panel: str | None, types: bool = False) -> str:
    return f"dustmap_map_{'types' if types else panel if panel else 'all'}.png"


def _check_output(path_text: str, formats: dict | None = None):
    """Check the output's suffix and folder before anything is computed; return (path, format)."""
    formats = FORMATS if formats is None else formats
    out = Path(path_text)
    fmt = formats.get(out.suffix.lower())
    if fmt is None:
        got = repr(out.suffix) if out.suffix else "(no suffix)"
        raise click.ClickException(f"{out}: unsupported output format {got}; use {', '.join(formats)}")
    if path_text.endswith(("/", os.sep)) or out.is_dir():  # "x.png/" names a folder, as to the shell
        raise click.ClickException(f"{out}: cannot write output (is a directory)")
    folder = Path(os.path.realpath(out)).parent if out.is_symlink() else out.parent  # a link's file is replaced
    if not folder.is_dir():
        raise click.ClickException(f"{out}: cannot write output (folder {folder} does not exist)")
    return out, fmt


def _check_distinct(out, json_out, overlay_path) -> None:
    """The figure, the --boundaries document and the --overlay input must be three files (also through links)."""
    from .common import output_is_input, same_file

    if json_out is not None and same_file(out, json_out):
        raise click.ClickException(f"{json_out}: is the figure's output {out}; write the boundaries to another file")
    for o in (out, json_out):
        if overlay_path is not None and o is not None and output_is_input(overlay_path, str(o)):
            raise click.ClickException(f"{o}: is the --overlay input file; write to another file")


def _output_error(exc: OSError, outputs) -> click.ClickException:
    """A failed write as one line naming the output as given, not its link's target or its temporary file
    (the output whose file or folder the error names; else the figure)."""
    where = outputs[0]
    if isinstance(exc.filename, str):
        name = Path(os.path.realpath(exc.filename))
        where = next((o for o in outputs if name in (Path(os.path.realpath(o)), Path(os.path.realpath(o)).parent)
                      or name.parent == Path(os.path.realpath(o)).parent), where)
    return click.ClickException(f"{where}: cannot write output ({exc.strerror or exc.__class__.__name__})")


@click.command("map", cls=Command, short_help="Draw the regime maps of Fig. 11: one panel or all eight.", context_settings=CONTEXT)
@params_options
@click.option("--panel", "panel", metavar="NAME", default=None, help=f"Draw one panel: {', '.join(PANEL_ORDER)}.")
@click.option("--all", "all_panels", is_flag=True, help="Draw the eight-panel figure (Fig. 11 layout).")
@click.option("--types", "types", is_flag=True, help="Draw Fig. 10: the collision type of (phi_p, phi_t), similar- and different-sized.")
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
    help=f"Pixels along each axis of --raster (2 ... {MAX_RESOLUTION}); the exact maps do not use it.",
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
@click.option("--support", is_flag=True, help="Add contours of the distance (dex) to the nearest Table 1 box of the panel.")
@click.option("--raster", is_flag=True, help="Draw the pixel raster of --resolution instead of the exact geometry (the previous method).")
@click.option(
    "--boundaries",
    "boundaries_path",
    metavar="FILE.json",
    default=None,
    help="With --panel: also write the exact regions and boundaries as JSON (schema dustmap-boundaries/1, docs/maps.md).",
)
@click.option("--dpi", type=float, default=200.0, show_default=True, help=f"Dots per inch of the output ({MIN_DPI} ... {MAX_DPI}; of the PNG, or of the --raster image in a PDF/SVG).")
@overlay_options
def map_command(panel, all_panels, types, output, params_path, set_items, r_m, no_experiments, support, raster,
                boundaries_path, dpi, overlay_path, radius, mass_weighted, overlay_bins, **held) -> None:
    """Draw the regime maps of Fig. 11 (Güttler et al. 2010), or Fig. 10 with --types.

    Projectile mass (1e-12..1e2 g) against collision velocity (1e-4..1e4
    cm/s), coloured by growth of the target (green: gains mass, yellow:
    neutral, red: loses mass), with outcome labels, threshold lines, striped
    probabilistic regions and the Table 1 experiments.  The regions are the
    exact geometry, drawn as vector paths.  The held-fixed assumptions
    (target mass ratio, porous/compact filling factors) are documented in
    docs/maps.md.

    \b
    Examples:
      dustmap map --panel pC -o pC.pdf --boundaries pC.json
      dustmap map --all --support
      dustmap map --types -o fig10.pdf
      dustmap map --all --overlay data0012.hdf5 --radius 1 --mass-weighted
    """
    drawing = Drawing(raster=raster, support=support, types=types)
    _check_options(panel, all_panels, held["resolution"], dpi, drawing, no_experiments, boundaries_path, overlay_path)
    params = resolve_params(params_path, set_items)
    settings = _settings(params, r_m, **held)
    overlay = load_overlay(overlay_path, radius, mass_weighted, overlay_bins, params, r_m, settings)  # before any output
    drawing = drawing._replace(overlay=overlay)
    experiments = None if no_experiments or types else _experiments()
    out, fmt = _check_output(output or _default_output(panel, types))
    json_out = _check_boundaries(boundaries_path)
    _check_distinct(out, json_out, overlay_path)
    from ..io.atomic import AtomicOutput, signals_deferred
    from ..maps.exact.shapes import GeometryError

    try:
        with ExitStack() as stack:  # both temporaries are created before anything is computed
            target = stack.enter_context(AtomicOutput(out, open_file=False))
            doc = stack.enter_context(AtomicOutput(json_out)) if json_out is not None else None
            _draw_and_save(panel, params, settings, experiments, target.path, fmt, dpi, drawing)
            if doc is not None:
                _write_boundaries(doc.file, panel, params, settings)
            with signals_deferred():  # both renames, or neither: a signal between them waits
                stack.close()
    except OSError as exc:
        raise _output_error(exc, [o for o in (out, json_out) if o is not None]) from None
    except GeometryError as exc:  # a setting the exact geometry cannot decompose: say so, and what still works
        raise click.ClickException(f"the exact geometry failed: {exc} (--raster draws the pixel map)") from None
    except MemoryError:
        raise click.ClickException(f"not enough memory for --resolution {held['resolution']}") from None
    echo_wrote(*(o for o in (out, json_out) if o is not None))


def _check_options(panel, all_panels, resolution: int, dpi: float, drawing: Drawing = Drawing(),
                   no_experiments: bool = False, boundaries_path=None, overlay_path=None) -> None:
    if sum((panel is not None, bool(all_panels), drawing.types)) != 1:
        raise OneLineUsageError("give exactly one of --panel NAME, --all or --types")
    if drawing.types:
        given = [name for name, on in (("--raster", drawing.raster), ("--support", drawing.support),
                                       ("--no-experiments", no_experiments), ("--boundaries", boundaries_path),
                                       ("--overlay", overlay_path)) if on]
        if given:
            raise OneLineUsageError(f"{given[0]} is for the regime maps, not --types")
    if boundaries_path is not None and panel is None:
        raise OneLineUsageError("--boundaries needs --panel NAME (one panel per document)")
    if panel is not None and panel not in PANEL_ORDER:
        raise OneLineUsageError(f"unknown panel '{panel}' (choose from {', '.join(PANEL_ORDER)})")
    if resolution < 2:
        raise click.ClickException(f"--resolution must be >= 2, got {resolution}")
    if resolution > MAX_RESOLUTION:
        raise click.ClickException(f"--resolution must be <= {MAX_RESOLUTION}, got {resolution}")
    if not (MIN_DPI <= dpi <= MAX_DPI):
        raise click.ClickException(f"--dpi must lie in [{MIN_DPI}, {MAX_DPI}], got {dpi:g}")
    if drawing.raster:
        _check_raster_memory(resolution, 1 if panel is not None else 8)


#: Memory a --raster map may take (docs/maps.md): beyond it the command refuses rather than swapping.
RASTER_MEMORY_BUDGET = 4 << 30
#: Peak bytes per pixel of a --raster map: 13 per kept panel (label, alt, growth, alt growth,
#: probability, stripes) plus ~60 of drawing temporaries of the panel being drawn
#: (measured: 1 panel at 3000 px peaks at 0.72 GB, all eight at 2000 px at 0.62 GB).
_BYTES_PER_PIXEL = {"panel": 13, "drawing": 60}


def _check_raster_memory(resolution: int, panels: int) -> None:
    """Refuse a --raster map whose estimated peak memory exceeds :data:`RASTER_MEMORY_BUDGET`."""
    per_px = _BYTES_PER_PIXEL["panel"] * panels + _BYTES_PER_PIXEL["drawing"]
    need = resolution * resolution * per_px
    if need > RASTER_MEMORY_BUDGET:
        most = int((RASTER_MEMORY_BUDGET / per_px) ** 0.5)
        what = "--all --raster" if panels > 1 else "--raster"
        raise click.ClickException(
            f"--resolution {resolution} with {what} needs about {need / 2**30:.1f} GiB, more than the "
            f"{RASTER_MEMORY_BUDGET >> 30} GiB budget (docs/maps.md); use --resolution {most} or less"
        )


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


def _check_boundaries(path_text):
    """The --boundaries output: a .json file in an existing folder (so never the figure itself)."""
    return None if path_text is None else _check_output(path_text, {".json": "json"})[0]


def _write_boundaries(file, panel, params, settings) -> None:
    from ..maps.exact import boundaries_document, exact_panel
    from ..maps.exact.document import dumps

    file.write(dumps(boundaries_document(exact_panel(panel, params, settings))))


def _maps(panel, params, settings, raster: bool):
    """One panel or all eight: exact geometries, or rasters with --raster."""
    if raster:
        from ..maps.grid import compute_all, compute_panel

        return compute_panel(panel, params, settings) if panel is not None else compute_all(params, settings)
    from ..maps.exact import exact_all, exact_panel

    return exact_panel(panel, params, settings) if panel is not None else exact_all(params, settings)


def _draw_and_save(panel, params, settings, experiments, path: str, fmt: str, dpi: float, drawing: Drawing = Drawing()) -> None:
    from .. import plot as plotting

    if drawing.types:
        fig = plotting.types_figure(dpi=dpi)
        plotting.draw_types(fig, params, settings)
    elif panel is not None:
        fig = plotting.panel_figure(dpi=dpi)
        arts = plotting.draw_single(fig, _maps(panel, params, settings, drawing.raster), experiments, support=drawing.support)
        draw_overlay_on(fig, arts, drawing.overlay, [panel])
    else:
        fig = plotting.composite_figure(dpi=dpi)
        arts = plotting.draw_all(fig, _maps(None, params, settings, drawing.raster), experiments, support=drawing.support)
        draw_overlay_on(fig, arts, drawing.overlay, PANEL_ORDER)
    _save(fig, path, fmt, dpi, plotting.save_metadata(fmt))


def _save(fig, path: str, fmt: str, dpi: float, metadata) -> None:
    """``fig.savefig``; into memory first where ``path`` is no regular file (a FIFO, a link to /dev/stdout):
    the PNG and PDF writers seek."""
    try:
        special = not stat.S_ISREG(os.stat(path).st_mode)
    except FileNotFoundError:
        special = False
    if not special:
        fig.savefig(path, format=fmt, dpi=dpi, metadata=metadata)
        return
    buf = io.BytesIO()
    fig.savefig(buf, format=fmt, dpi=dpi, metadata=metadata)
    with open(path, "wb") as fh:
        fh.write(buf.getvalue())
