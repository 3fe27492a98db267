"""Adaptive (quadtree) refinement of a regime map: evaluate the panel rules only near boundaries.

:func:`refine_panel` computes the same map as :func:`dustmap.maps.grid.compute_panel`
at a high effective resolution: a coarse grid, refined only around pixels
whose neighbours differ, with the same panel rules evaluated on the refined
points.  The benchmarks chart its speed against accuracy
(``benchmarks/accuracy.py``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..model.collision_types import TYPES
from ..model.outcomes import region_key
from ..model.panels import PanelInputs, evaluate_panel, label_growth
from ..model.params import Params, load_params
from .grid import CHUNK_PIXELS, PanelMap, compute_panel
from .settings import MapSettings, check_panel, log_grid

__all__ = ["MAX_REFINED_RESOLUTION", "RefinedLevel", "RefinedPanel", "refine_panel"]

#: Largest effective grid of :func:`refine_panel` (pixels per axis).
MAX_REFINED_RESOLUTION = 1 << 16

# the 8 neighbours of a pixel (row, column offsets)
_NEIGHBOURS = tuple((di, dj) for di in (-1, 0, 1) for dj in (-1, 0, 1) if (di, dj) != (0, 0))


@dataclass(frozen=True)
class RefinedLevel:
    """The pixels evaluated at one level of :func:`refine_panel`.

    Level ``k`` is the grid of ``base * 2**k`` pixels per axis; ``rows`` and
    ``cols`` index its pixels (sorted by ``rows * n + cols``), the other
    arrays hold the panel's outcome there (as in :class:`PanelMap`).
    """

    level: int
    n: int
    rows: np.ndarray
    cols: np.ndarray
    label: np.ndarray
    alt: np.ndarray
    p_label: np.ndarray
    growth: np.ndarray
    alt_growth: np.ndarray

    @property
    def ids(self) -> np.ndarray:
        """Linear pixel ids ``rows * n + cols`` (sorted)."""
        return self.rows.astype(np.int64) * self.n + self.cols

    @property
    def key(self) -> np.ndarray:
        return region_key(self.label, self.alt, self.growth)


@dataclass(frozen=True, eq=False)
class RefinedPanel:
    """Result of :func:`refine_panel`: a panel map stored as a quadtree.

    ``levels[0]`` is the full coarse grid (``base`` x ``base``); ``levels[k]``
    holds only the pixels of the ``base * 2**k`` grid that were evaluated.
    Every other pixel of the finest grid takes the value of its nearest
    evaluated ancestor.  :meth:`region_key` and :meth:`to_panel_map` expand
    this to the dense grid of ``resolution`` pixels per axis.

    Attributes
    ----------
    panel, settings, params, r_m, ratio, phi_p, phi_t
        As in :class:`PanelMap` (``settings.resolution`` is not used).
    base : int
        Coarse grid size.
    resolution : int
        Effective grid size ``base * 2**(len(levels) - 1)``.
    levels : tuple of RefinedLevel
    """

    panel: str
    settings: MapSettings
    params: Params
    r_m: float
    ratio: float
    phi_p: float
    phi_t: float
    base: int
    resolution: int
    levels: tuple

    @property
    def n_evaluated(self) -> int:
        """Number of point evaluations of the panel rules."""
        return int(sum(lv.rows.size for lv in self.levels))

    @property
    def fraction_evaluated(self) -> float:
        """:attr:`n_evaluated` as a fraction of the ``resolution**2`` pixels of a full grid."""
        return self.n_evaluated / float(self.resolution) ** 2

    def _expand(self, attr: str, dtype) -> np.ndarray:
        """Dense (resolution x resolution) grid of one attribute (or ``"key"``)."""
        lv0 = self.levels[0]
        grid = np.asarray(getattr(lv0, attr), dtype=dtype).reshape(lv0.n, lv0.n)
        for lv in self.levels[1:]:
            grid = np.repeat(np.repeat(grid, 2, axis=0), 2, axis=1)
            grid[lv.rows, lv.cols] = getattr(lv, attr)
        return grid

    def region_key(self) -> np.ndarray:
        """Dense int16 region key at :attr:`resolution` (as :meth:`PanelMap.region_key`)."""
        return self._expand("key", np.int16)

    def to_panel_map(self) -> PanelMap:
        """The dense :class:`PanelMap` at :attr:`resolution` (memory: ~13 bytes per pixel).

        Labels, alternatives and growth colours are those of the full grid
        wherever the refinement saw every boundary.  ``p_label`` is exact at
        evaluated pixels and where the outcome is certain; inside a striped
        region a pixel that was not evaluated has its ancestor's probability
        (pP's P_stick varies with mass within the region; the region key, and
        so the refinement, does not look at it).
        """
        n = self.resolution
        m_edges, m = log_grid(*self.settings.m_range, n)
        v_edges, v = log_grid(*self.settings.v_range, n)
        alt = self._expand("alt", np.int8)
        return PanelMap(
            panel=self.panel,
            settings=self.settings.replace(resolution=n),
            params=self.params,
            r_m=self.r_m,
            ratio=self.ratio,
            phi_p=self.phi_p,
            phi_t=self.phi_t,
            mass=m,
            velocity=v,
            mass_edges=m_edges,
            velocity_edges=v_edges,
            label=self._expand("label", np.int8),
            alt=alt,
            p_label=self._expand("p_label", float),
            growth=self._expand("growth", np.int8),
            alt_growth=self._expand("alt_growth", np.int8),
            hatched=alt >= 0,
        )


def _lookup(levels: list, key0: np.ndarray, lev: int, rows: np.ndarray, cols: np.ndarray) -> np.ndarray:
    """Region key of pixels (rows, cols) of level ``lev``: their nearest evaluated ancestor's."""
    out = np.empty(rows.size, dtype=np.int16)
    todo = np.arange(rows.size)
    for k in range(lev, 0, -1):
        if todo.size == 0:
            return out
        ids_k, key_k, n_k = levels[k]
        shift = lev - k
        q = (rows[todo] >> shift).astype(np.int64) * n_k + (cols[todo] >> shift)
        pos = np.minimum(np.searchsorted(ids_k, q), ids_k.size - 1)
        hit = ids_k[pos] == q
        out[todo[hit]] = key_k[pos[hit]]
        todo = todo[~hit]
    out[todo] = key0[rows[todo] >> lev, cols[todo] >> lev]
    return out


def refine_panel(
    panel: str,
    params: Params | None = None,
    settings: MapSettings | None = None,
    base: int = 64,
    levels: int = 6,
) -> RefinedPanel:
    """One panel by adaptive (quadtree) refinement of a coarse grid.

    The panel is evaluated on a ``base`` x ``base`` grid (as
    :func:`compute_panel`).  A pixel is *flagged* when one of its 8
    neighbours has a different region key (label, alternative or growth
    colour, :meth:`PanelMap.region_key`); the 2 x 2 children of every flagged
    pixel are evaluated on the grid of twice the resolution, and so on for
    ``levels`` levels.  The points are the pixel centres of the finer grid
    (the same numbers :func:`compute_panel` uses at that resolution) and are
    evaluated with the library's panel rules on 1-D point arrays
    (:class:`~dustmap.model.panels.PanelInputs`, :func:`~dustmap.model.panels.evaluate_panel`).

    Only pixels near a boundary are evaluated, so the cost grows with the
    boundary length (~ resolution) instead of the area (~ resolution**2).
    Every evaluated pixel equals the full grid's pixel at that resolution.
    A feature that is seen by no pixel centre of the coarse grid, nor of any
    refined pixel (an island or sliver thinner than a coarse pixel that
    touches no coarse centre), is missed.

    Parameters
    ----------
    panel, params, settings
        As :func:`compute_panel`; ``settings.resolution`` is ignored.
    base : int
        Coarse grid size (2 ... MAX_RESOLUTION).
    levels : int
        Refinement levels (>= 0); the effective grid is ``base * 2**levels``
        pixels per axis, at most :data:`MAX_REFINED_RESOLUTION`.

    Returns
    -------
    RefinedPanel
    """
    check_panel(panel)
    if isinstance(levels, bool) or not isinstance(levels, (int, np.integer)) or levels < 0:
        raise ValueError(f"levels must be an integer >= 0, got {levels!r}")
    if isinstance(base, (int, np.integer)) and base * 2**levels > MAX_REFINED_RESOLUTION:
        raise ValueError(f"base * 2**levels must be at most {MAX_REFINED_RESOLUTION}, got {base * 2**levels}")
    p = load_params() if params is None else params
    s = MapSettings() if settings is None else settings
    coarse = compute_panel(panel, p, s.replace(resolution=base))  # validates base and the settings
    n0 = int(base)
    r0, c0 = np.divmod(np.arange(n0 * n0, dtype=np.int64), n0)
    out = [
        RefinedLevel(
            0, n0, r0.astype(np.int32), c0.astype(np.int32), coarse.label.ravel(), coarse.alt.ravel(),
            coarse.p_label.ravel(), coarse.growth.ravel(), coarse.alt_growth.ravel(),
        )
    ]
    key0 = coarse.region_key()
    fr, fc = np.nonzero(_flag_dense(key0))
    lookup: list = [None]  # per level k >= 1: (sorted ids, keys, n_k)
    n = n0
    for k in range(1, levels + 1):
        n *= 2
        lv = _evaluate_children(panel, coarse, p, s, k, n, fr, fc)
        out.append(lv)
        lookup.append((lv.ids, lv.key, n))
        if k == levels or lv.rows.size == 0:
            continue
        fr, fc = _flag_sparse(lv, lookup, key0, k)
    return RefinedPanel(
        panel=panel,
        settings=s,
        params=p,
        r_m=coarse.r_m,
        ratio=coarse.ratio,
        phi_p=coarse.phi_p,
        phi_t=coarse.phi_t,
        base=n0,
        resolution=n0 * 2**levels,
        levels=tuple(out),
    )


def _flag_dense(key0: np.ndarray) -> np.ndarray:
    """Pixels of the coarse grid with a differing 8-neighbour."""
    flag = np.zeros(key0.shape, dtype=bool)
    for a, b in (
        ((slice(None), slice(1, None)), (slice(None), slice(None, -1))),
        ((slice(1, None), slice(None)), (slice(None, -1), slice(None))),
        ((slice(1, None), slice(1, None)), (slice(None, -1), slice(None, -1))),
        ((slice(1, None), slice(None, -1)), (slice(None, -1), slice(1, None))),
    ):
        d = key0[a] != key0[b]
        flag[a] |= d
        flag[b] |= d
    return flag


def _evaluate_children(panel, coarse: PanelMap, p, s: MapSettings, k: int, n: int, fr, fc) -> RefinedLevel:
    """Level ``k`` (``n`` pixels per axis): the 2 x 2 children of the flagged pixels (fr, fc), sorted by id."""
    rows = (2 * fr[:, None] + np.array([0, 0, 1, 1])).ravel()
    cols = (2 * fc[:, None] + np.array([0, 1, 0, 1])).ravel()
    ids = rows.astype(np.int64) * n + cols
    order = np.argsort(ids, kind="stable")
    rows, cols = rows[order].astype(np.int32), cols[order].astype(np.int32)
    _, m_c = log_grid(*s.m_range, n)
    _, v_c = log_grid(*s.v_range, n)
    lab = np.empty(rows.size, dtype=np.int8)
    alt = np.empty(rows.size, dtype=np.int8)
    pl = np.empty(rows.size, dtype=float)
    for a in range(0, rows.size, CHUNK_PIXELS):
        b = min(a + CHUNK_PIXELS, rows.size)
        mp = m_c[rows[a:b]]
        inputs = PanelInputs(mp, mp * coarse.ratio, v_c[cols[a:b]], coarse.phi_p, coarse.phi_t, p, m_mu_s1=mp)
        lab[a:b], alt[a:b], pl[a:b] = evaluate_panel(panel, inputs)
    ctype = TYPES.index(panel)
    vv = v_c[cols]
    growth = label_growth(lab, ctype, vv, p)
    alt_growth = np.where(alt >= 0, label_growth(alt, ctype, vv, p), np.int8(-1)).astype(np.int8)
    return RefinedLevel(k, n, rows, cols, lab, alt, pl, growth, alt_growth)


def _flag_sparse(lv: RefinedLevel, lookup: list, key0: np.ndarray, k: int):
    """Evaluated pixels of level ``k`` and their neighbours wherever the two differ: (rows, cols) to refine."""
    n, rows, cols, ids, key = lv.n, lv.rows, lv.cols, lv.ids, lv.key
    flagged = []
    for di, dj in _NEIGHBOURS:
        nr = rows + di
        nc = cols + dj
        ok = (nr >= 0) & (nr < n) & (nc >= 0) & (nc < n)
        src = np.flatnonzero(ok)
        nk = _lookup(lookup, key0, k, nr[src], nc[src])
        diff = src[nk != key[src]]
        if diff.size:
            flagged.append(ids[diff])
            flagged.append(nr[diff].astype(np.int64) * n + nc[diff])
    f = np.unique(np.concatenate(flagged)) if flagged else np.empty(0, dtype=np.int64)
    return np.divmod(f, n)
