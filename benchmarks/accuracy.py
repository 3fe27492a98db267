"""Speed against accuracy of the regime-map computation, and throughput against batch size.

Three ways of computing a panel of Fig. 11 are compared with a reference:

* **raster** -- :func:`dustmap.maps.compute_panel`, one evaluation per pixel,
  at increasing resolution;
* **refine** -- :func:`dustmap.maps.refine_panel`, a coarse raster refined
  (quadtree) only where neighbouring pixels differ, at increasing depth;
* **exact** -- :func:`dustmap.maps.exact.exact_panel`, the regions as
  polygons (one point per method; :mod:`benchmarks.bench_exact`).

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

import statistics
import time

import numpy as np

from dustmap.maps import PANEL_ORDER, MapSettings, compute_panel, refine_panel

from benchmarks.reference import BISECT_STEPS, Reference, Scan, reference

__all__ = ["compare", "study", "mismatch_length", "mismatch_intervals", "pair_code", "median_time"]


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
    mi = np.minimum((ref.line_pos * n_m).astype(np.int64), n_m - 1)  # method line of each ref line
    ii, px, _, pright = _method_lines(mkey)
    cnt = np.bincount(mi, minlength=n_m)
    first = np.cumsum(cnt) - cnt
    rep = cnt[ii]
    tot = int(rep.sum())
    offs = np.arange(tot) - np.repeat(np.cumsum(rep) - rep, rep)
    m_line = np.repeat(first[ii], rep) + offs
    return mismatch_length(ref, m_line, np.repeat(px, rep), np.repeat(pright, rep), mkey[mi, 0])


def mismatch_length(ref: Scan, m_line, m_pos, m_right, m_start) -> float:
    """Mean over the reference lines of the length where a method's step function differs from them.

    The method is given on the reference lines themselves: breakpoints
    (line, position, key to the right) and the key at position 0 of every line.
    """
    line, x0, x1, _, _ = mismatch_intervals(ref, m_line, m_pos, m_right, m_start)
    return float(np.sum(x1 - x0) / ref.n)


def mismatch_intervals(ref: Scan, m_line, m_pos, m_right, m_start):
    """The intervals where a method's step function differs from the reference lines.

    Returns
    -------
    line, start, stop, ref_key, method_key : ndarray
        One entry per maximal piece between consecutive breakpoints of either.
    """
    L = ref.n
    lines = np.arange(L)
    ev_line = np.concatenate([lines, lines, ref.bp_line, m_line])
    ev_x = np.concatenate([np.full(L, -1.0), np.full(L, -0.5), ref.bp_pos, m_pos])
    ev_kind = np.concatenate([np.zeros(L, bool), np.ones(L, bool), np.zeros(ref.bp_line.size, bool), np.ones(m_line.size, bool)])
    ev_key = np.concatenate([ref.start_key, m_start, ref.bp_right, m_right])
    order = np.lexsort((ev_x, ev_line))
    ev_line, ev_x, ev_kind, ev_key = ev_line[order], ev_x[order], ev_kind[order], ev_key[order]
    idx = np.arange(ev_line.size)
    cur_ref = ev_key[np.maximum.accumulate(np.where(~ev_kind, idx, -1))]
    cur_m = ev_key[np.maximum.accumulate(np.where(ev_kind, idx, -1))]
    nxt = np.empty_like(ev_x)
    nxt[:-1] = np.where(ev_line[1:] == ev_line[:-1], ev_x[1:], 1.0)
    nxt[-1] = 1.0
    start, stop = np.clip(ev_x, 0.0, 1.0), np.clip(nxt, 0.0, 1.0)
    bad = (cur_ref != cur_m) & (stop > start)
    return ev_line[bad], start[bad], stop[bad], cur_ref[bad], cur_m[bad]


def pair_code(a, b):
    """One code per unordered pair of region keys."""
    a = a.astype(np.int64)
    b = b.astype(np.int64)
    return np.minimum(a, b) * 1024 + np.maximum(a, b)


def _line_errors(ref: Scan, mkey: np.ndarray):
    """Per reference breakpoint: distance (dex) to the nearest method breakpoint
    between the same two regions on the method line containing it (NaN: unmatched)."""
    n_m = mkey.shape[0]
    ii, px, pl, pr = _method_lines(mkey)
    codes, inv = np.unique(np.concatenate([pair_code(pl, pr), pair_code(ref.bp_left, ref.bp_right)]), return_inverse=True)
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
    c1 = pair_code(mkey[ii, jj], mkey[ii, jj + 1])
    ii, jj = np.nonzero(mkey[1:, :] != mkey[:-1, :])
    x2 = (jj + 0.5) / n_v * dex_v
    y2 = (ii + 1) / n_m * dex_m
    c2 = pair_code(mkey[ii, jj], mkey[ii + 1, jj])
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
    rc = np.concatenate([pair_code(ref.rows.bp_left, ref.rows.bp_right), pair_code(ref.cols.bp_left, ref.cols.bp_right)])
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
def median_time(fn, repeats: int, min_total: float = 0.0):
    """Median wall time of ``fn()`` over ``repeats`` runs (after one warm-up run)."""
    out = fn()
    ts = []
    t_all = time.perf_counter()
    while len(ts) < repeats or (time.perf_counter() - t_all < min_total and len(ts) < 50):
        t0 = time.perf_counter()
        fn()
        ts.append(time.perf_counter() - t0)
    return statistics.median(ts), out


def _panel_study(panel, params, s, raster, base, levels, ref_lines, ref_scan, repeats) -> dict:
    """Both methods on one panel against its exact reference."""
    ref = reference(panel, params, s, ref_lines, ref_scan)
    res = {"reference_seconds": ref.seconds, "raster": [], "refine": []}
    for n in raster:
        reps = repeats if n <= 2048 else max(1, min(3, repeats))
        t, pm = median_time(lambda: compute_panel(panel, params, s.replace(resolution=n)), reps, min_total=0.2)
        res["raster"].append({"resolution": n, "seconds": t, "evaluations": n * n, **compare(pm.region_key(), ref)})
        del pm
    for lev in levels:
        t, rp = median_time(lambda: refine_panel(panel, params, s, base=base, levels=lev), repeats, min_total=0.2)
        acc = compare(rp.region_key(), ref)
        res["refine"].append({"levels": lev, "resolution": rp.resolution, "seconds": t, "evaluations": rp.n_evaluated, **acc})
        del rp
    from benchmarks.bench_exact import exact_entry  # the exact geometry, on the same reference

    res["exact"] = [exact_entry(panel, params, s, ref, repeats)]
    return res


def _all_panels(per_panel: dict, methods=("raster", "refine", "exact")) -> dict:
    """All panels together: total time, mean accuracy, worst boundary point."""
    panels = list(per_panel)
    agg = {}
    for method in methods:
        rows = []
        for k in range(len(per_panel[panels[0]][method])):
            entries = [per_panel[p][method][k] for p in panels]
            rows.append(
                {
                    "resolution": entries[0]["resolution"],
                    **({"levels": entries[0]["levels"]} if "levels" in entries[0] else {}),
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
    return agg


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
        res = out["panels"][panel] = _panel_study(panel, params, s, raster, base, levels, ref_lines, ref_scan, repeats)
        r_last, f_last, ex = res["raster"][-1], res["refine"][-1], res["exact"][0]
        log(
            f"  accuracy {panel}: reference {res['reference_seconds']:.1f} s; raster {r_last['resolution']}: "
            f"{r_last['seconds'] * 1e3:.0f} ms, {r_last['misclassified']:.1e} misclassified; "
            f"refine {f_last['resolution']}: {f_last['seconds'] * 1e3:.0f} ms, {f_last['misclassified']:.1e}; "
            f"exact: {ex['seconds'] * 1e3:.1f} ms, {ex['misclassified']:.1e}, worst {ex['err_max_dex']:.1e} dex"
        )
    if len(out["panels"]) > 1:
        out["all"] = _all_panels(out["panels"])
    return out
