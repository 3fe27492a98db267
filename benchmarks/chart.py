"""The speed-accuracy chart, ``figures/speed_accuracy.png``: three panels from the benchmark results.

Left and middle: map accuracy (misclassified area, boundary position error)
against computation time for the raster, the refinement and the exact
geometry (:mod:`benchmarks.accuracy`, :mod:`benchmarks.bench_exact`; the
exact method is one point per series, its misclassified fraction drawn at
:data:`FLOOR` when it is below); right: throughput against batch size
(:mod:`benchmarks.bench_scaling`).  Drawn onto a bare Figure (no pyplot).
"""

from __future__ import annotations

import numpy as np

__all__ = ["plot"]

C_RASTER = "#1f5fa8"
C_REFINE = "#c0392b"
C_OUTCOME = "#6c3483"
C_EXACT = "#1e8449"
#: Misclassified fractions below this are drawn at it (the exact method has 0 after arbitration).
FLOOR = 1e-15


def _mark_points(ax, xs, ys, labels, color, dx=4, dy=4):
    for x, y, t in zip(xs, ys, labels):
        ax.annotate(t, (x, y), textcoords="offset points", xytext=(dx, dy), fontsize=6, color=color)


def _log_axes(ax):
    from matplotlib.ticker import LogLocator, NullFormatter

    ax.set_xscale("log")
    ax.set_yscale("log")
    for axis in (ax.xaxis, ax.yaxis):
        axis.set_major_locator(LogLocator(base=10.0, numticks=12))
        axis.set_minor_locator(LogLocator(base=10.0, subs=np.arange(2, 10) * 0.1, numticks=12))
        axis.set_minor_formatter(NullFormatter())
    ax.grid(True, which="major", lw=0.4, color="0.85")
    ax.tick_params(labelsize=8)


def _series(acc: dict) -> list:
    """(name, data, (marker, linestyle), linewidth) of the curves: two example panels and all panels."""
    names = list(acc["panels"])
    shown = [p for p in ("pP", "pC") if p in names] or names[:2]
    marks = [("o", "--"), ("s", "-.")]
    series = [(f"panel {p}", acc["panels"][p], marks[i], 0.9) for i, p in enumerate(shown)]
    if "all" in acc:
        series.append((f"all {len(names)} panels (times summed, errors averaged)", acc["all"], ("D", "-"), 1.8))
    return series


def _accuracy_panels(ax0, ax1, acc: dict) -> None:
    from matplotlib.lines import Line2D

    series = _series(acc)
    main = series[-1][0]
    for name, data, (mk, ls), lw in series:
        for method, color in (("raster", C_RASTER), ("refine", C_REFINE)):
            rows = data[method]
            t = np.array([r["seconds"] for r in rows])
            f = np.array([max(r["misclassified"], FLOOR) for r in rows])
            e = np.array([r["err_mean_dex"] for r in rows])
            alpha = 1.0 if name == main else 0.55
            ax0.plot(t, f, ls=ls, marker=mk, ms=3.5, lw=lw, color=color, alpha=alpha)
            ax1.plot(t, e, ls=ls, marker=mk, ms=3.5, lw=lw, color=color, alpha=alpha)
            if name == main:
                emax = np.array([r["err_max_dex"] for r in rows])
                ax1.plot(t, emax, ls=":", marker=mk, ms=3.0, lw=0.9, color=color, mfc="white")
                up = method == "raster"
                keep = [i for i, r in enumerate(rows) if up or r["resolution"] >= 1024]
                lab = [str(rows[i]["resolution"]) for i in keep]
                _mark_points(ax0, t[keep], f[keep], lab, color, dx=-2 if up else 3, dy=5 if up else -9)
                _mark_points(ax1, t[keep], e[keep], lab, color, dx=-2 if up else 3, dy=5 if up else -9)
    _exact_points(ax0, ax1, series, main)
    for ax, ylabel, title in (
        (ax0, "misclassified fraction of the log-log panel area", "Map accuracy against time"),
        (ax1, "boundary position error [dex]", "Boundary position error against time"),
    ):
        _log_axes(ax)
        ax.set_xlabel("computation time [s] (one panel; all panels: summed)")
        ax.set_ylabel(ylabel)
        ax.set_title(title, fontsize=10)
    handles = [
        Line2D([], [], color=C_RASTER, lw=1.8, label="raster: compute_panel (numbers: pixels per axis)"),
        Line2D([], [], color=C_REFINE, lw=1.8, label=f"refine: refine_panel, {acc['refine_base']}$^2$ base (effective pixels)"),
        Line2D([], [], color=C_EXACT, lw=0, marker="*", ms=8, label=f"exact: exact_panel, polygons (misclassified < {FLOOR:g} drawn at it)"),
    ]
    handles += [Line2D([], [], color="0.3", marker=mk, ls=ls, lw=lw, ms=3.5, label=name) for name, _, (mk, ls), lw in series]
    ax0.legend(handles=handles, fontsize=6.5, loc="center left", framealpha=0.92)
    h1 = [
        Line2D([], [], color="0.3", marker="D", ls="-", lw=1.8, ms=3.5, label="mean over all exact boundary points"),
        Line2D([], [], color="0.3", marker="D", ls=":", lw=0.9, ms=3.0, mfc="white", label="maximum (worst boundary point)"),
    ]
    ax1.legend(handles=h1, fontsize=6.5, loc="center left", framealpha=0.92)


def _exact_points(ax0, ax1, series, main: str) -> None:
    """The exact method: one star per series (misclassified area; mean and, for all panels, worst boundary error)."""
    for name, data, _, _ in series:
        rows = data.get("exact") or []
        if not rows:
            continue
        r = rows[0]
        big = name == main
        kw = dict(marker="*", ms=10 if big else 7, color=C_EXACT, ls="none", alpha=1.0 if big else 0.55, zorder=5)
        ax0.plot([r["seconds"]], [max(r["misclassified"], FLOOR)], **kw)
        ax1.plot([r["seconds"]], [r["err_mean_dex"]], **kw)
        if big:
            ax1.plot([r["seconds"]], [r["err_max_dex"]], marker="*", ms=9, color=C_EXACT, mfc="white", ls="none", zorder=5)
            _mark_points(ax0, [r["seconds"]], [max(r["misclassified"], FLOOR)], ["exact"], C_EXACT)
            _mark_points(ax1, [r["seconds"]], [r["err_mean_dex"]], ["exact"], C_EXACT)


def _throughput_panel(ax2, thr: dict, targets: dict | None) -> None:
    for key, color, lab in (("classify", C_RASTER, "dustmap.classify"), ("outcome", C_OUTCOME, "dustmap.outcome (with products)")):
        rows = thr.get(key) or []
        if rows:
            ax2.plot([r["batch"] for r in rows], [r["per_second"] for r in rows], marker="o", ms=3.5, lw=1.3, color=color, label=lab)
    if thr.get("scalar_per_second"):
        ax2.plot([1], [thr["scalar_per_second"]], marker="*", ms=9, ls="none", color=C_RASTER,
                 label="dustmap.classify, one collision of Python floats (scalar path)")
    if thr.get("oracle_per_second"):
        ax2.axhline(thr["oracle_per_second"], color="0.35", ls="--", lw=1.0, label="scalar oracle (tests/oracle.py)")
    for key, color in (("classify", C_RASTER), ("outcome", C_OUTCOME)):
        if targets and targets.get(key):
            ax2.axhline(targets[key], color=color, ls=":", lw=1.0, label=f"target, {key}: {targets[key] / 1e6:g} M/s")
    half = thr.get("half_peak_batch")
    if half:
        ax2.axvline(half, color="0.55", lw=0.8, ls="-")
        ax2.axvspan(0.5, half, color="0.94", zorder=0)
        ax2.text(half / 1.4, 0.10, "per-call overhead\ndominates", transform=ax2.get_xaxis_transform(),
                 ha="right", va="center", fontsize=7, color="0.3")
        ax2.text(half * 1.4, 0.47, f"half of peak\nat ~{half:.0f}\nper call", transform=ax2.get_xaxis_transform(),
                 ha="left", va="center", fontsize=7, color="0.3")
    _log_axes(ax2)
    ax2.set_xlim(0.5, max(r["batch"] for r in thr["classify"]) * 2)
    ax2.set_xlabel("batch size [collisions per call]")
    ax2.set_ylabel("throughput [collisions / s]")
    ax2.set_title("Throughput against batch size (one core)", fontsize=10)
    ax2.legend(fontsize=6.5, loc="lower right", framealpha=0.92)


def plot(acc: dict, thr: dict, path, targets: dict | None = None) -> None:
    """Write the three-panel speed-accuracy chart to ``path`` (PNG, 200 dpi)."""
    from matplotlib.figure import Figure

    fig = Figure(figsize=(13.0, 4.8), dpi=200, layout="constrained")
    ax0, ax1, ax2 = fig.subplots(1, 3)
    _accuracy_panels(ax0, ax1, acc)
    _throughput_panel(ax2, thr, targets)
    fig.savefig(path, dpi=200)
