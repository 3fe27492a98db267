"""Speed against accuracy of the regime-map computation, and throughput against batch size.

Two ways of computing a panel of Fig. 11 are compared with a reference:

* **raster** -- :func:`dustmap.maps.compute_panel`, one evaluation per pixel,
  at increasing resolution;
* **refine** -- :func:`dustmap.maps.refine_panel`, a coarse raster refined
  (quadtree) only where neighbouring pixels differ, at increasing depth.

**Reference.**  The boundaries are located *along lines*, to machine
precision: ``ref_rows`` mass rows are scanned in velocity at ``ref_scan + 1``
points, and every change of the region key (label, alternative, growth
colour; :meth:`dustmap.maps.PanelMap.region_key`) between two scan points is
bisected (:data:`BISECT_STEPS` steps) with the panel rules evaluated at single
points.  Each row is thus known exactly as a piecewise-constant function of
log10 v.  The same is done for ``ref_cols`` velocity columns scanned in mass.
A bracket whose midpoint shows a third region is split in two, so a region
narrower than a scan step is still found if a bisection midpoint lands in it;
one that no scan point or midpoint touches is missed (e.g. the last few 1e-4
dex of a polygon tip).

**Misclassified area.**  For every reference row the length (in log10 v) on
which a method's region differs from the exact row is computed exactly; the
mean over the rows is the misclassified fraction of the log-log panel area.
That is exact in velocity and a midpoint rule in mass; the same from the
columns is exact in mass and a midpoint rule in velocity.  The reported value
is the mean of the two, and half their difference is the reference's own
uncertainty (``area_uncertainty``; it comes from boundaries parallel to the
scan lines).

**Boundary position error.**  For each exact breakpoint of a reference row,
the nearest breakpoint between the same two regions in the method's pixel
row containing it: |Δ log10 v| in dex (8 dex across the axis); likewise for
columns, |Δ log10 m| (14 dex).  A reference breakpoint whose pair of regions
does not occur in the method's line is *unmatched* (rows within a pixel of a
boundary parallel to them, or a feature the method misses); their share is
reported, and their error shows in the area.

Everything here uses the library's own panel rules; it measures the
discretisation of the map, not the model.
"""

from __future__ import annotations

import math
import statistics
import time
from dataclasses import dataclass

import numpy as np

from dustmap.maps import PANEL_ORDER, MapSettings, compute_panel, panel_filling_factors, refine_panel, validate_settings
from dustmap import TYPES
from dustmap.model.outcomes import region_key
from dustmap.model.panels import PanelInputs, evaluate_panel, label_growth

__all__ = [
    "BISECT_STEPS",
    "Scan",
    "exact_scan",
    "compare",
    "study",
    "throughput_vs_batch",
    "plot",
]

#: Bisection steps per breakpoint: 2^-34 of a scan step, < 1e-13 of the axis.
BISECT_STEPS = 34
#: Points per evaluation block (as dustmap.maps.CHUNK_PIXELS).
_BLOCK = 1 << 18


# --------------------------------------------------------------------------
# panel evaluation on grids and points (library functions only)
# --------------------------------------------------------------------------
class _Panel:
    """One panel with the quantities the maps hold fixed (docs/model.md D2)."""

    def __init__(self, panel: str, params, settings: MapSettings):
        self.panel = panel
        self.params = params
        self.settings = settings
        validate_settings(settings, params)
        self.ratio = float(settings.ratio_different if panel[1].isupper() else settings.ratio_similar)
        self.phip, self.phit = panel_filling_factors(panel, settings)
        self.ctype = TYPES.index(panel)
        self.lm = (math.log10(settings.m_range[0]), math.log10(settings.m_range[1]))
        self.lv = (math.log10(settings.v_range[0]), math.log10(settings.v_range[1]))

    def mass(self, y):
        """Axis fraction (0..1) -> projectile mass [g]."""
        return 10.0 ** (self.lm[0] + np.asarray(y, dtype=float) * (self.lm[1] - self.lm[0]))

    def vel(self, x):
        """Axis fraction (0..1) -> velocity [cm/s]."""
        return 10.0 ** (self.lv[0] + np.asarray(x, dtype=float) * (self.lv[1] - self.lv[0]))

    def keys(self, mp, v) -> np.ndarray:
        """Region key at broadcast (mp, v): (n, 1) x (1, k) grids or 1-D points."""
        mp = np.asarray(mp, dtype=float)
        v = np.asarray(v, dtype=float)
        c = PanelInputs(mp, mp * self.ratio, v, self.phip, self.phit, self.params, m_mu_s1=mp)
        lab, alt, _ = evaluate_panel(self.panel, c)
        vb = np.broadcast_to(v, lab.shape)
        g = label_growth(lab, self.ctype, vb, self.params)
        return region_key(lab, alt, g)

    def grid_keys(self, mp: np.ndarray, v: np.ndarray) -> np.ndarray:
        """(len(mp), len(v)) region keys, in blocks of rows."""
        out = np.empty((mp.size, v.size), dtype=np.int16)
        step = max(1, _BLOCK // v.size)
        for i in range(0, mp.size, step):
            out[i : i + step] = self.keys(mp[i : i + step, None], v[None, :])
        return out

    def point_keys(self, mp: np.ndarray, v: np.ndarray) -> np.ndarray:
        out = np.empty(mp.size, dtype=np.int16)
        for i in range(0, mp.size, _BLOCK):
            out[i : i + _BLOCK] = self.keys(mp[i : i + _BLOCK], v[i : i + _BLOCK])
        return out


# --------------------------------------------------------------------------
# the reference: exact breakpoints along lines
# --------------------------------------------------------------------------
@dataclass(frozen=True)
class Scan:
    """Exact region changes along ``n`` parallel lines (rows or columns).

    Positions are axis fractions (0..1).  ``line_pos[l]`` is where line l
    crosses the other axis; breakpoints are sorted by (line, pos).
    """

    axis: str  # "row": lines of constant mass, positions in velocity; "col": the reverse
    line_pos: np.ndarray
    start_key: np.ndarray
    bp_line: np.ndarray
    bp_pos: np.ndarray
    bp_left: np.ndarray
    bp_right: np.ndarray
    dex: float  # decades spanned by the position axis

    @property
    def n(self) -> int:
        return int(self.line_pos.size)


def exact_scan(pan: _Panel, n_lines: int, n_scan: int, axis: str) -> Scan:
    """Scan ``n_lines`` lines (at the centres of ``n_lines`` equal bands) at
    ``n_scan + 1`` points each, then bisect every change of region key."""
    lines = (np.arange(n_lines) + 0.5) / n_lines
    pos = np.arange(n_scan + 1) / n_scan
    if axis == "row":
        grid = pan.grid_keys(pan.mass(lines), pan.vel(pos))  # (lines, scan)
        dex = pan.lv[1] - pan.lv[0]
    else:
        grid = pan.grid_keys(pan.mass(pos), pan.vel(lines)).T.copy()  # -> (lines, scan)
        dex = pan.lm[1] - pan.lm[0]
    li, jj = np.nonzero(grid[:, 1:] != grid[:, :-1])
    k_lo = grid[li, jj]
    k_hi = grid[li, jj + 1]
    lo = pos[jj].copy()
    hi = pos[jj + 1].copy()
    li = li.astype(np.int64)
    for _ in range(BISECT_STEPS):
        mid = 0.5 * (lo + hi)
        fixed = lines[li]
        if axis == "row":
            k = pan.point_keys(pan.mass(fixed), pan.vel(mid))
        else:
            k = pan.point_keys(pan.mass(mid), pan.vel(fixed))
        left = k == k_lo
        right = (k == k_hi) & ~left
        third = ~left & ~right  # a region between the two: the bracket holds two changes, split it
        lo_n = np.where(left, mid, lo)
        hi_n = np.where(left, hi, mid)
        kh_n = np.where(third, k, k_hi)
        t = np.flatnonzero(third)
        lo = np.concatenate([lo_n, mid[t]])
        hi = np.concatenate([hi_n, hi[t]])
        k_lo = np.concatenate([k_lo, k[t]])
        k_hi = np.concatenate([kh_n, k_hi[t]])
        li = np.concatenate([li, li[t]])
    bp = 0.5 * (lo + hi)
    order = np.lexsort((bp, li))
    li, bp, k_lo, k_hi = li[order], bp[order], k_lo[order], k_hi[order]
    return Scan(
        axis=axis,
        line_pos=lines,
        start_key=grid[:, 0].copy(),
        bp_line=li,
        bp_pos=bp,
        bp_left=k_lo,
        bp_right=k_hi,
        dex=float(dex),
    )


@dataclass(frozen=True)
class Reference:
    rows: Scan
    cols: Scan
    seconds: float


def reference(panel: str, params, settings: MapSettings, n_lines: int, n_scan: int) -> Reference:
    pan = _Panel(panel, params, settings)
    t0 = time.perf_counter()
    rows = exact_scan(pan, n_lines, n_scan, "row")
    cols = exact_scan(pan, n_lines, n_scan, "col")
    return Reference(rows, cols, time.perf_counter() - t0)


# --------------------------------------------------------------------------
# comparing a method's dense key grid with the reference
# --------------------------------------------------------------------------
def _method_lines(mkey: np.ndarray):
    """Breakpoints of each line (row) of a dense key grid: line, pos, left, right."""
    n_pos = mkey.shape[1]
    ii, jj = np.nonzero(mkey[:, 1:] != mkey[:, :-1])
    return ii.astype(np.int64), (jj + 1) / n_pos, mkey[ii, jj], mkey[ii, jj + 1]


def _line_area(ref: Scan, mkey: np.ndarray) -> float:
    """Mean over the reference lines of the length where ``mkey`` differs from them."""
    n_m = mkey.shape[0]
    L = ref.n
    mi = np.minimum((ref.line_pos * n_m).astype(np.int64), n_m - 1)  # method line of each ref line
    ii, px, _, pright = _method_lines(mkey)
    cnt = np.bincount(mi, minlength=n_m)
    first = np.cumsum(cnt) - cnt
    rep = cnt[ii]
    tot = int(rep.sum())
    offs = np.arange(tot) - np.repeat(np.cumsum(rep) - rep, rep)
    m_line = np.repeat(first[ii], rep) + offs
    lines = np.arange(L)
    ev_line = np.concatenate([lines, lines, ref.bp_line, m_line])
    ev_x = np.concatenate([np.full(L, -1.0), np.full(L, -0.5), ref.bp_pos, np.repeat(px, rep)])
    ev_kind = np.concatenate([np.zeros(L, bool), np.ones(L, bool), np.zeros(ref.bp_line.size, bool), np.ones(tot, bool)])
    ev_key = np.concatenate([ref.start_key, mkey[mi, 0], ref.bp_right, np.repeat(pright, rep)])
    order = np.lexsort((ev_x, ev_line))
    ev_line, ev_x, ev_kind, ev_key = ev_line[order], ev_x[order], ev_kind[order], ev_key[order]
    idx = np.arange(ev_line.size)
    cur_ref = ev_key[np.maximum.accumulate(np.where(~ev_kind, idx, -1))]
    cur_m = ev_key[np.maximum.accumulate(np.where(ev_kind, idx, -1))]
    nxt = np.empty_like(ev_x)
    nxt[:-1] = np.where(ev_line[1:] == ev_line[:-1], ev_x[1:], 1.0)
    nxt[-1] = 1.0
    length = np.clip(nxt, 0.0, 1.0) - np.clip(ev_x, 0.0, 1.0)
    return float(np.sum(length * (cur_ref != cur_m)) / L)


def _pair(a, b):
    a = a.astype(np.int64)
    b = b.astype(np.int64)
    return np.minimum(a, b) * 1024 + np.maximum(a, b)


def _line_errors(ref: Scan, mkey: np.ndarray):
    """Per reference breakpoint: distance (dex) to the nearest method breakpoint
    between the same two regions on the method line containing it (NaN: unmatched)."""
    n_m = mkey.shape[0]
    ii, px, pl, pr = _method_lines(mkey)
    codes, inv = np.unique(np.concatenate([_pair(pl, pr), _pair(ref.bp_left, ref.bp_right)]), return_inverse=True)
    npair = codes.size
    g_m = ii * npair + inv[: ii.size]
    g_q = np.minimum((ref.line_pos[ref.bp_line] * n_m).astype(np.int64), n_m - 1) * npair + inv[ii.size :]
    order = np.lexsort((px, g_m))
    g_m, px = g_m[order], px[order]
    comb = g_m.astype(float) + px * 0.5  # positions are in (0, 1): g + x/2 is ordered like (g, x)
    q = g_q.astype(float) + ref.bp_pos * 0.5
    err = np.full(q.size, np.inf)
    if g_m.size:
        pos = np.searchsorted(comb, q)
        for c in (pos - 1, pos):
            ok = (c >= 0) & (c < g_m.size)
            cc = np.where(ok, c, 0)
            ok &= g_m[cc] == g_q
            err = np.where(ok, np.minimum(err, np.abs(px[cc] - ref.bp_pos)), err)
    err = err * ref.dex
    err[~np.isfinite(err)] = np.nan
    return err


def _method_points(mkey: np.ndarray, dex_v: float, dex_m: float):
    """Boundary points of a dense key grid in dex: its row and column crossings.

    Row crossings lie on a vertical pixel edge at a pixel row's centre, column
    crossings on a horizontal edge at a column's centre.  Returns x (log10 v
    from the axis start), y (log10 m), pair code.
    """
    n_m, n_v = mkey.shape
    ii, jj = np.nonzero(mkey[:, 1:] != mkey[:, :-1])
    x1 = (jj + 1) / n_v * dex_v
    y1 = (ii + 0.5) / n_m * dex_m
    c1 = _pair(mkey[ii, jj], mkey[ii, jj + 1])
    ii, jj = np.nonzero(mkey[1:, :] != mkey[:-1, :])
    x2 = (jj + 0.5) / n_v * dex_v
    y2 = (ii + 1) / n_m * dex_m
    c2 = _pair(mkey[ii, jj], mkey[ii + 1, jj])
    return np.concatenate([x1, x2]), np.concatenate([y1, y2]), np.concatenate([c1, c2])


def _nearest_same_pair(px, py, pc, qx, qy, qc, h0: float, block: int = 1 << 16) -> np.ndarray:
    """Distance from each query point to the nearest point with the same pair code.

    Bucket search on a grid of cell size h (3 x 3 cells around the query),
    repeated with 8x larger cells for queries that found nothing, up to the
    whole panel.  inf where the pair does not occur at all.
    """
    out = np.full(qx.size, np.inf)
    codes, inv = np.unique(np.concatenate([pc, qc]), return_inverse=True)
    pk, qk = inv[: pc.size].astype(np.int64), inv[pc.size :].astype(np.int64)
    todo = np.arange(qx.size)
    h = h0
    span = max(float(np.max(px, initial=0.0)), float(np.max(py, initial=0.0)),
               float(np.max(qx, initial=0.0)), float(np.max(qy, initial=0.0))) + 1.0
    while todo.size and px.size:
        w = int(span / h) + 3
        cid = (pk * w + (px / h).astype(np.int64)) * w + (py / h).astype(np.int64)
        order = np.argsort(cid, kind="stable")
        cid_s, sx, sy = cid[order], px[order], py[order]
        found_any = np.zeros(todo.size, dtype=bool)
        for b0 in range(0, todo.size, block):
            q = todo[b0 : b0 + block]
            cx = (qx[q] / h).astype(np.int64)
            cy = (qy[q] / h).astype(np.int64)
            best = np.full(q.size, np.inf)
            for dx in (-1, 0, 1):
                for dy in (-1, 0, 1):
                    ok = (cx + dx >= 0) & (cy + dy >= 0)
                    ids = (qk[q] * w + cx + dx) * w + cy + dy
                    lo = np.searchsorted(cid_s, ids, "left")
                    hi = np.searchsorted(cid_s, ids, "right")
                    n = np.where(ok, hi - lo, 0)
                    tot = int(n.sum())
                    if tot == 0:
                        continue
                    qi = np.repeat(np.arange(q.size), n)
                    ci = np.repeat(lo, n) + (np.arange(tot) - np.repeat(np.cumsum(n) - n, n))
                    d = np.hypot(sx[ci] - qx[q][qi], sy[ci] - qy[q][qi])
                    np.minimum.at(best, qi, d)
            # a hit further than h may not be the nearest: accept only d <= h
            good = best <= h
            out[q[good]] = best[good]
            found_any[b0 : b0 + block] = good
        todo = todo[~found_any]
        if h > 2 * span:
            break
        h *= 8.0
    return out


def compare(mkey: np.ndarray, ref: Reference) -> dict:
    """Accuracy of a dense region-key grid (rows = mass, columns = velocity)."""
    a_row = _line_area(ref.rows, mkey)
    a_col = _line_area(ref.cols, np.ascontiguousarray(mkey.T))
    dv, dm = ref.rows.dex, ref.cols.dex
    # 2-D: every exact breakpoint of the reference lines -> nearest method boundary point of the same pair
    rx = np.concatenate([ref.rows.bp_pos * dv, ref.cols.line_pos[ref.cols.bp_line] * dv])
    ry = np.concatenate([ref.rows.line_pos[ref.rows.bp_line] * dm, ref.cols.bp_pos * dm])
    rc = np.concatenate([_pair(ref.rows.bp_left, ref.rows.bp_right), _pair(ref.cols.bp_left, ref.cols.bp_right)])
    mx, my, mc = _method_points(mkey, dv, dm)
    h = 1.5 * max(dv / mkey.shape[1], dm / mkey.shape[0])
    d2 = _nearest_same_pair(mx, my, mc, rx, ry, rc, h)
    ok = np.isfinite(d2)
    # along the rows only: |delta log10 v| to the nearest same-pair crossing of the method's row
    e_v = _line_errors(ref.rows, mkey)
    e_v = e_v[np.isfinite(e_v)]

    def st(e, f):
        return float(f(e)) if e.size else float("nan")

    return {
        "misclassified": 0.5 * (a_row + a_col),
        "misclassified_rows": a_row,
        "misclassified_cols": a_col,
        "area_uncertainty": 0.5 * abs(a_row - a_col),
        "err_mean_dex": st(d2[ok], np.mean),
        "err_p99_dex": st(d2[ok], lambda e: np.percentile(e, 99)),
        "err_max_dex": st(d2[ok], np.max),
        "err_row_mean_dex": st(e_v, np.mean),
        "err_row_p99_dex": st(e_v, lambda e: np.percentile(e, 99)),
        "err_row_max_dex": st(e_v, np.max),
        "unmatched": float(np.mean(~ok)) if ok.size else 0.0,
        "n_breakpoints": int(ok.size),
    }


# --------------------------------------------------------------------------
# timing
# --------------------------------------------------------------------------
def _median_time(fn, repeats: int, min_total: float = 0.0):
    """Median wall time of ``fn()`` over ``repeats`` runs (after one warm-up run)."""
    out = fn()
    ts = []
    t_all = time.perf_counter()
    while len(ts) < repeats or (time.perf_counter() - t_all < min_total and len(ts) < 50):
        t0 = time.perf_counter()
        fn()
        ts.append(time.perf_counter() - t0)
    return statistics.median(ts), out


def study(
    params,
    panels=PANEL_ORDER,
    raster=(64, 128, 256, 512, 1024, 2048, 4096),
    base: int = 64,
    levels=(0, 1, 2, 3, 4, 5, 6, 7),
    ref_lines: int = 32768,
    ref_scan: int = 4096,
    repeats: int = 5,
    settings: MapSettings | None = None,
    log=print,
) -> dict:
    """Time and accuracy of both methods for each panel (see the module docstring)."""
    s = MapSettings() if settings is None else settings
    out = {
        "reference": {
            "lines": ref_lines,
            "scan_points": ref_scan + 1,
            "bisection_steps": BISECT_STEPS,
            "description": (
                f"{ref_lines} mass rows scanned in velocity and {ref_lines} velocity columns scanned in mass "
                f"at {ref_scan + 1} points, every region change bisected {BISECT_STEPS} times "
                "with the panel rules at single points"
            ),
        },
        "raster_resolutions": list(raster),
        "refine_base": base,
        "refine_levels": list(levels),
        "panels": {},
    }
    for panel in panels:
        ref = reference(panel, params, s, ref_lines, ref_scan)
        res = {"reference_seconds": ref.seconds, "raster": [], "refine": []}
        for n in raster:
            reps = repeats if n <= 2048 else max(1, min(3, repeats))
            t, pm = _median_time(lambda: compute_panel(panel, params, s.replace(resolution=n)), reps, min_total=0.2)
            acc = compare(pm.region_key(), ref)
            res["raster"].append({"resolution": n, "seconds": t, "evaluations": n * n, **acc})
            del pm
        for lev in levels:
            t, rp = _median_time(lambda: refine_panel(panel, params, s, base=base, levels=lev), repeats, min_total=0.2)
            acc = compare(rp.region_key(), ref)
            res["refine"].append(
                {"levels": lev, "resolution": rp.resolution, "seconds": t, "evaluations": rp.n_evaluated, **acc}
            )
            del rp
        out["panels"][panel] = res
        r_last, f_last = res["raster"][-1], res["refine"][-1]
        log(
            f"  accuracy {panel}: reference {ref.seconds:.1f} s; raster {r_last['resolution']}: "
            f"{r_last['seconds'] * 1e3:.0f} ms, {r_last['misclassified']:.1e} misclassified; "
            f"refine {f_last['resolution']}: {f_last['seconds'] * 1e3:.0f} ms, {f_last['misclassified']:.1e}"
        )
    # all panels together: total time, mean accuracy
    if len(out["panels"]) > 1:
        agg = {}
        for method in ("raster", "refine"):
            rows = []
            for k in range(len(out["panels"][panels[0]][method])):
                entries = [out["panels"][p][method][k] for p in panels]
                rows.append(
                    {
                        "resolution": entries[0]["resolution"],
                        **({"levels": entries[0]["levels"]} if method == "refine" else {}),
                        "seconds": sum(e["seconds"] for e in entries),
                        "evaluations": sum(e["evaluations"] for e in entries),
                        "misclassified": float(np.mean([e["misclassified"] for e in entries])),
                        "area_uncertainty": float(np.mean([e["area_uncertainty"] for e in entries])),
                        "err_mean_dex": float(np.nanmean([e["err_mean_dex"] for e in entries])),
                        "err_max_dex": float(np.nanmax([e["err_max_dex"] for e in entries])),
                        "unmatched": float(np.mean([e["unmatched"] for e in entries])),
                    }
                )
            agg[method] = rows
        out["all"] = agg
    return out


def throughput_vs_batch(sample, params, sizes, fn, min_time: float = 0.25, best_of: int = 3) -> list[dict]:
    """Collisions per second of ``fn(m1, m2, v, phi1, phi2, params)`` against batch size.

    For each size the batch is the first ``n`` collisions of ``sample``; calls
    are repeated until ``min_time`` has passed, the best of ``best_of`` such
    groups is kept.
    """
    m1, m2, v, f1, f2 = sample
    out = []
    for n in sizes:
        args = (m1[:n], m2[:n], v[:n], f1[:n], f2[:n])
        fn(*args, params)
        best = math.inf
        for _ in range(best_of):
            k = 0
            t0 = time.perf_counter()
            while True:
                fn(*args, params)
                k += 1
                dt = time.perf_counter() - t0
                if dt >= min_time or (n >= 1_000_000 and k >= 1):
                    break
            best = min(best, dt / k)
        out.append({"batch": int(n), "seconds_per_call": best, "per_second": n / best})
    return out


# --------------------------------------------------------------------------
# the chart
# --------------------------------------------------------------------------
_C_RASTER = "#1f5fa8"
_C_REFINE = "#c0392b"
_C_OUTCOME = "#6c3483"


def _mark_points(ax, xs, ys, labels, color, dx=4, dy=4):
    for x, y, t in zip(xs, ys, labels):
        ax.annotate(t, (x, y), textcoords="offset points", xytext=(dx, dy), fontsize=6, color=color)


def _log_axes(ax):
    from matplotlib.ticker import LogLocator, NullFormatter

    for axis in (ax.xaxis, ax.yaxis):
        axis.set_major_locator(LogLocator(base=10.0, numticks=12))
        axis.set_minor_locator(LogLocator(base=10.0, subs=np.arange(2, 10) * 0.1, numticks=12))
        axis.set_minor_formatter(NullFormatter())
    ax.grid(True, which="major", lw=0.4, color="0.85")
    ax.tick_params(labelsize=8)


def plot(acc: dict, thr: dict, path, targets: dict | None = None) -> None:
    """Write the three-panel speed-accuracy chart to ``path`` (PNG, 200 dpi)."""
    from matplotlib.figure import Figure
    from matplotlib.lines import Line2D

    fig = Figure(figsize=(13.0, 4.8), dpi=200, layout="constrained")
    ax0, ax1, ax2 = fig.subplots(1, 3)
    names = list(acc["panels"])
    shown = [p for p in ("pP", "pC") if p in names] or names[:2]
    marks = [("o", "--"), ("s", "-.")]
    series = [(f"panel {p}", acc["panels"][p], marks[i], 0.9) for i, p in enumerate(shown)]
    if "all" in acc:
        series.append((f"all {len(names)} panels (times summed, errors averaged)", acc["all"], ("D", "-"), 1.8))
    main = series[-1][0]
    for name, data, (mk, ls), lw in series:
        for method, color in (("raster", _C_RASTER), ("refine", _C_REFINE)):
            rows = data[method]
            t = np.array([r["seconds"] for r in rows])
            f = np.array([max(r["misclassified"], 1e-9) for r in rows])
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
    ax0.set_xscale("log")
    ax0.set_yscale("log")
    ax0.set_xlabel("computation time [s] (one panel; all panels: summed)")
    ax0.set_ylabel("misclassified fraction of the log-log panel area")
    ax0.set_title("Map accuracy against time", fontsize=10)
    ax1.set_xscale("log")
    ax1.set_yscale("log")
    ax1.set_xlabel("computation time [s] (one panel; all panels: summed)")
    ax1.set_ylabel("boundary position error [dex]")
    ax1.set_title("Boundary position error against time", fontsize=10)
    for ax in (ax0, ax1):
        _log_axes(ax)
    handles = [
        Line2D([], [], color=_C_RASTER, lw=1.8, label="raster: compute_panel (numbers: pixels per axis)"),
        Line2D([], [], color=_C_REFINE, lw=1.8, label=f"refine: refine_panel, {acc['refine_base']}$^2$ base (effective pixels)"),
    ]
    handles += [Line2D([], [], color="0.3", marker=mk, ls=ls, lw=lw, ms=3.5, label=name) for name, _, (mk, ls), lw in series]
    ax0.legend(handles=handles, fontsize=6.5, loc="lower left", framealpha=0.92)
    h1 = [
        Line2D([], [], color="0.3", marker="D", ls="-", lw=1.8, ms=3.5, label="mean over all exact boundary points"),
        Line2D([], [], color="0.3", marker="D", ls=":", lw=0.9, ms=3.0, mfc="white", label="maximum (worst boundary point)"),
    ]
    ax1.legend(handles=h1, fontsize=6.5, loc="lower left", framealpha=0.92)

    # throughput against batch size
    for key, color, lab in (("classify", _C_RASTER, "dustmap.classify"), ("outcome", _C_OUTCOME, "dustmap.outcome (with products)")):
        rows = thr.get(key) or []
        if rows:
            ax2.plot([r["batch"] for r in rows], [r["per_second"] for r in rows], marker="o", ms=3.5, lw=1.3, color=color, label=lab)
    if thr.get("oracle_per_second"):
        ax2.axhline(thr["oracle_per_second"], color="0.35", ls="--", lw=1.0, label="scalar oracle (tests/oracle.py)")
    if targets:
        if targets.get("classify"):
            ax2.axhline(targets["classify"], color=_C_RASTER, ls=":", lw=1.0, label=f"target, classify: {targets['classify'] / 1e6:g} M/s")
        if targets.get("outcome"):
            ax2.axhline(targets["outcome"], color=_C_OUTCOME, ls=":", lw=1.0, label=f"target, outcome: {targets['outcome'] / 1e6:g} M/s")
    half = thr.get("half_peak_batch")
    if half:
        ax2.axvline(half, color="0.55", lw=0.8, ls="-")
        ax2.axvspan(0.5, half, color="0.94", zorder=0)
        ax2.text(half / 1.4, 0.10, "per-call overhead\ndominates", transform=ax2.get_xaxis_transform(),
                 ha="right", va="center", fontsize=7, color="0.3")
        ax2.text(half * 1.4, 0.47, f"half of peak\nat ~{half:.0f}\nper call", transform=ax2.get_xaxis_transform(),
                 ha="left", va="center", fontsize=7, color="0.3")
    ax2.set_xscale("log")
    ax2.set_yscale("log")
    ax2.set_xlim(0.5, max(r["batch"] for r in thr["classify"]) * 2)
    ax2.set_xlabel("batch size [collisions per call]")
    ax2.set_ylabel("throughput [collisions / s]")
    ax2.set_title("Throughput against batch size (one core)", fontsize=10)
    _log_axes(ax2)
    ax2.legend(fontsize=6.5, loc="lower right", framealpha=0.92)
    fig.savefig(path, dpi=200)
