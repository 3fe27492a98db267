"""The exact geometry (dustmap.maps.exact) in the speed-accuracy study: time per panel, boundary error.

**Time.**  :func:`dustmap.maps.exact.exact_panel` plus the label anchors of
every polygon (what a figure needs), median wall time per panel, and
:func:`dustmap.maps.exact.exact_all` with all anchors as one number (target:
all eight panels in < 20 ms).

**Accuracy**, against the same bisected reference as the raster and the
refinement (:mod:`benchmarks.reference`; 2^-34 of a scan step, < 1e-13 of
an axis).  The geometry's boundaries are intersected with every reference
line (a mass row or a velocity column), which gives its exact step function
on that line:

* *misclassified area*: as for the other methods
  (:func:`benchmarks.accuracy.mismatch_length`), rows and columns averaged,
  with every interval where the geometry and the reference differ
  *arbitrated by the panel rules* at its midpoint: the reference misses
  features thinner than a scan step that no bisection midpoint touches (the
  tip of the pP S3 region near its kink, the Exp 18 polygon's tips in pC),
  which the geometry has; such intervals are counted as
  ``reference_missed`` (length, and the rules' verdict) and not as an error
  of the geometry;
* *boundary position error along the lines*: for each reference breakpoint,
  the distance to the nearest crossing of the geometry between the same two
  regions on the same line (dex of that axis);
* *2-D boundary error*: for each reference breakpoint, the distance (dex,
  in the log10 v - log10 m plane) to the nearest boundary segment between
  the same two regions.

The comparison keeps positions as plain floats (no packed sort keys), so
errors far below 1e-9 dex are resolved.
"""

from __future__ import annotations

import statistics
import time

import numpy as np

from dustmap.maps import PANEL_ORDER, MapSettings
from dustmap.maps.exact import exact_all, exact_panel

from benchmarks.accuracy import median_time, mismatch_intervals, pair_code
from benchmarks.reference import Reference, Scan, reference

__all__ = ["with_anchors", "line_crossings", "compare_exact", "exact_entry", "run"]


def with_anchors(g):
    """Compute every polygon's label anchor (lazy in the geometry) and return the geometry."""
    for r in g.regions:
        for pg in r.polygons:
            pg.anchor  # noqa: B018 - computed on first access
    return g


def _segments(g):
    """All boundary segments in log10: (x0, y0, x1, y1), left and right key codes."""
    segs, left, right = [], [], []
    for b in g.boundaries:
        L = np.log10(b.points)
        if b.closed:
            L = np.vstack([L, L[:1]])
        segs.append(np.column_stack([L[:-1], L[1:]]))
        left += [b.left.code] * (len(L) - 1)
        right += [b.right.code] * (len(L) - 1)
    return np.concatenate(segs), np.array(left, dtype=np.int64), np.array(right, dtype=np.int64)


def line_crossings(g, scan: Scan):
    """The geometry on the reference lines of ``scan``: (line, pos, key right of it) of every crossing, start keys.

    Positions are axis fractions along the line; a segment is crossed where
    the line lies in its half-open range (so a vertex on a line counts once).
    """
    (x0, x1, y0, y1) = g.log_extent
    seg, left, right = _segments(g)
    if scan.axis == "row":  # lines of constant log m, positions in log v
        fixed = y0 + scan.line_pos * (y1 - y0)
        a0, a1, b0, b1, lo, span = seg[:, 1], seg[:, 3], seg[:, 0], seg[:, 2], x0, x1 - x0
        low_is_left = seg[:, 3] > seg[:, 1]  # walking upwards, the left side is at lower v
    else:  # lines of constant log v, positions in log m
        fixed = x0 + scan.line_pos * (x1 - x0)
        a0, a1, b0, b1, lo, span = seg[:, 0], seg[:, 2], seg[:, 1], seg[:, 3], y0, y1 - y0
        low_is_left = seg[:, 2] < seg[:, 0]  # walking towards lower v, the left side is at lower m
    f = fixed[:, None]
    hit = (np.minimum(a0, a1) <= f) & (f < np.maximum(a0, a1))
    li, si = np.nonzero(hit)
    t = (fixed[li] - a0[si]) / (a1[si] - a0[si])
    pos = (b0[si] + t * (b1[si] - b0[si]) - lo) / span
    key_right = np.where(low_is_left[si], right[si], left[si])
    o = np.lexsort((pos, li))
    if scan.axis == "row":
        start = g.locate(np.full(scan.n, g.extent[0]), 10.0**fixed)
    else:
        start = g.locate(10.0**fixed, np.full(scan.n, g.extent[2]))
    key_left = np.where(low_is_left[si], left[si], right[si])
    return li[o], pos[o], key_right[o], key_left[o], start.astype(np.int64)


def _nearest_on_line(q_line, q_pos, q_pair, m_line, m_pos, m_pair) -> np.ndarray:
    """|Δpos| from each query to the nearest method item on the same line with the same pair (inf: none)."""
    n_q = q_line.size
    line = np.concatenate([q_line, m_line])
    pair = np.concatenate([q_pair, m_pair])
    pos = np.concatenate([q_pos, m_pos])
    is_m = np.concatenate([np.zeros(n_q, bool), np.ones(m_line.size, bool)])
    o = np.lexsort((pos, pair, line))
    line, pair, pos, is_m, src = line[o], pair[o], pos[o], is_m[o], o
    idx = np.arange(o.size)
    prev = np.maximum.accumulate(np.where(is_m, idx, -1))
    nxt = np.minimum.accumulate(np.where(is_m, idx, o.size)[::-1])[::-1]
    out = np.full(n_q, np.inf)
    q = np.flatnonzero(~is_m)
    for nb in (prev[q], nxt[q]):
        ok = (nb >= 0) & (nb < o.size)
        nbc = np.where(ok, nb, 0)
        ok &= (line[nbc] == line[q]) & (pair[nbc] == pair[q])
        out[src[q]] = np.where(ok, np.minimum(out[src[q]], np.abs(pos[nbc] - pos[q])), out[src[q]])
    return out


def _segment_distance(g, ref: Reference, block: int = 4096) -> np.ndarray:
    """2-D distance (dex) of every reference breakpoint to the nearest boundary segment of the same pair."""
    x0, x1, y0, y1 = g.log_extent
    rows, cols = ref.rows, ref.cols
    qx = np.concatenate([x0 + rows.bp_pos * (x1 - x0), x0 + cols.line_pos[cols.bp_line] * (x1 - x0)])
    qy = np.concatenate([y0 + rows.line_pos[rows.bp_line] * (y1 - y0), y0 + cols.bp_pos * (y1 - y0)])
    qp = np.concatenate([pair_code(rows.bp_left, rows.bp_right), pair_code(cols.bp_left, cols.bp_right)])
    seg, left, right = _segments(g)
    sp = pair_code(left, right)
    out = np.full(qx.size, np.inf)
    for code in np.unique(qp):
        s = seg[sp == code]
        qi = np.flatnonzero(qp == code)
        if not s.size:
            continue
        ax, ay, dx, dy = s[:, 0], s[:, 1], s[:, 2] - s[:, 0], s[:, 3] - s[:, 1]
        L2 = np.where(dx * dx + dy * dy > 0, dx * dx + dy * dy, 1.0)
        for b in range(0, qi.size, block):
            i = qi[b : b + block]
            px, py = qx[i, None] - ax, qy[i, None] - ay
            t = np.clip((px * dx + py * dy) / L2, 0.0, 1.0)
            out[i] = np.sqrt(np.min((px - t * dx) ** 2 + (py - t * dy) ** 2, axis=1))
    return out


def _arbitrated(g, scan: Scan, m_line, m_pos, m_right, start) -> tuple[float, float]:
    """(misclassified, reference-missed) mean lengths along the lines; the rules decide who is right."""
    from dustmap.maps.exact import PanelFrame

    line, a, b, k_ref, k_geo = mismatch_intervals(scan, m_line, m_pos, m_right, start)
    if not line.size:
        return 0.0, 0.0
    x0, x1, y0, y1 = g.log_extent
    mid, fixed = 0.5 * (a + b), scan.line_pos[line]
    fx, fy = (mid, fixed) if scan.axis == "row" else (fixed, mid)
    truth = PanelFrame.of(g).keys_log(x0 + fx * (x1 - x0), y0 + fy * (y1 - y0))
    geo_right = truth == k_geo
    return float(np.sum((b - a)[~geo_right]) / scan.n), float(np.sum((b - a)[geo_right]) / scan.n)


def compare_exact(g, ref: Reference) -> dict:
    """Accuracy of an exact geometry against the reference (keys as :func:`benchmarks.accuracy.compare`)."""
    area, missed, line_err = [], [], []
    for scan in (ref.rows, ref.cols):
        m_line, m_pos, m_right, m_left, start = line_crossings(g, scan)
        wrong, ref_missed = _arbitrated(g, scan, m_line, m_pos, m_right, start)
        area.append(wrong)
        missed.append(ref_missed)
        e = _nearest_on_line(scan.bp_line, scan.bp_pos, pair_code(scan.bp_left, scan.bp_right),
                             m_line, m_pos, pair_code(m_left, m_right)) * scan.dex
        line_err.append(e)
    d2 = _segment_distance(g, ref)
    ok = np.isfinite(d2)
    e_v = line_err[0][np.isfinite(line_err[0])]
    return {
        "misclassified": 0.5 * (area[0] + area[1]),
        "misclassified_rows": area[0],
        "misclassified_cols": area[1],
        "area_uncertainty": 0.5 * abs(area[0] - area[1]),
        "reference_missed": 0.5 * (missed[0] + missed[1]),
        "err_mean_dex": float(np.mean(d2[ok])) if ok.any() else float("nan"),
        "err_p99_dex": float(np.percentile(d2[ok], 99)) if ok.any() else float("nan"),
        "err_max_dex": float(np.max(d2[ok])) if ok.any() else float("nan"),
        "err_row_mean_dex": float(np.mean(e_v)) if e_v.size else float("nan"),
        "err_row_max_dex": float(np.max(e_v)) if e_v.size else float("nan"),
        "err_line_max_dex": float(max(np.max(e[np.isfinite(e)], initial=0.0) for e in line_err)),
        "unmatched": float(np.mean(~ok)) if ok.size else 0.0,
        "n_breakpoints": int(ok.size),
    }


def exact_entry(panel: str, params, settings: MapSettings, ref: Reference, repeats: int) -> dict:
    """Time (median, with anchors) and accuracy of one panel's exact geometry."""
    t, g = median_time(lambda: with_anchors(exact_panel(panel, params, settings)), repeats, min_total=0.2)
    evaluations = 5 * g.n_trapezoids + 21  # centre + 4 inset points per trapezoid, the 7 x 3 discovery grid
    return {"resolution": None, "seconds": t, "evaluations": evaluations, "n_trapezoids": g.n_trapezoids,
            "sampled": g.sampled, **compare_exact(g, ref)}


def _time_all(params, repeats: int) -> dict:
    """exact_all with every anchor: median and best wall time of ``repeats`` runs (after a warm-up)."""
    def once():
        for g in exact_all(params).values():
            with_anchors(g)

    once()
    ts = []
    for _ in range(max(repeats, 5)):
        t0 = time.perf_counter()
        once()
        ts.append(time.perf_counter() - t0)
    return {"all_seconds": statistics.median(ts), "all_best_seconds": min(ts), "all_repeats": len(ts)}


def run(ctx) -> dict:
    """The benchmark-suite entry: timing of all eight panels; errors from the accuracy study (or a small reference)."""
    res = _time_all(ctx.params, 3 * ctx.cfg["map_repeats"] + 5)
    per = {}
    acc = ctx.results.get("accuracy")
    if acc:
        per = {p: d["exact"][0] for p, d in acc["panels"].items() if "exact" in d}
        res["reference"] = acc["reference"]["description"]
    else:
        s = MapSettings()
        for p in PANEL_ORDER:
            per[p] = exact_entry(p, ctx.params, s, reference(p, ctx.params, s, 1024, 1024), 1)
        res["reference"] = "1024 rows and columns scanned at 1025 points, bisected (no accuracy study in this run)"
    res["panels"] = per
    res["err_max_dex"] = max(d["err_max_dex"] for d in per.values())
    res["err_line_max_dex"] = max(d["err_line_max_dex"] for d in per.values())
    res["misclassified_max"] = max(d["misclassified"] for d in per.values())
    ctx.log(f"  exact: all eight panels {res['all_seconds'] * 1e3:.1f} ms (best {res['all_best_seconds'] * 1e3:.1f}); "
            f"worst boundary error {res['err_max_dex']:.1e} dex over {len(per)} panels")
    return res
