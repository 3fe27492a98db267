"""The fragment population of a collision on a mass grid (Sect. 3.3, Eqs. mass_dist_cum and mass_dist).

A fragmentation outcome (S4, F1, F2, F3) leaves a population of fragments of
total mass ``frag_mass`` whose cumulative mass distribution is the power law
of Eq. mass_dist_cum: the mass in fragments lighter than m is
``frag_mass * (m / m_largest) ** kappa`` up to the largest fragment
``frag_largest`` (D15), and the number density per unit mass is
Eq. mass_dist, n(m) ~ m^(kappa - 2), i.e. n(a) ~ a^lambda with
lambda = 3 kappa - 4 (D25).  A grid code (DustPy's mass bins, for example)
needs that mass per bin: :func:`fragment_mass_in_bins`.
"""

from __future__ import annotations

import numpy as np

__all__ = ["fragment_mass_in_bins", "fragment_mass_below"]


def _below(mf: np.ndarray, largest: np.ndarray, kappa: float, m: np.ndarray) -> np.ndarray:
    has = (mf > 0) & (largest > 0)
    x = np.where(has & (m > 0), np.minimum(m / np.where(has, largest, 1.0), 1.0), 0.0)
    return np.where(has, mf * x**kappa, 0.0)


def fragment_mass_below(products, m) -> np.ndarray:
    """Mass in fragments lighter than ``m`` [g] (Eq. mass_dist_cum): ``frag_mass * min(m / frag_largest, 1) ** kappa``.

    Broadcasts ``m`` against the collisions' shape; 0 where there is no fragment
    population (or ``m <= 0``), ``frag_mass`` from ``m = frag_largest`` on.
    """
    m = np.asarray(m, dtype=np.float64)
    if not np.all(m >= 0):  # also NaN
        raise ValueError("fragment_mass_below: m must be masses >= 0 [g] (inf: all of the population)")
    return _below(np.asarray(products.frag_mass, dtype=np.float64), np.asarray(products.frag_largest, dtype=np.float64),
                  float(products.frag_kappa), m)


def fragment_mass_in_bins(products, edges) -> np.ndarray:
    """The fragment mass of each collision in the mass bins ``edges[k] <= m < edges[k + 1]`` [g].

    Parameters
    ----------
    products : Products
        One outcome branch (``o.primary``, ``o.alternative``, ``o.breakup`` or
        ``dustmap.draw(o, u).products``), any shape.
    edges : 1-D array_like
        Increasing bin edges in g, ``edges[0] >= 0``; with ``edges[0] = 0`` and
        ``edges[-1] >= frag_largest`` the bins hold all of ``frag_mass``.

    Returns
    -------
    ndarray
        Shape ``products.frag_mass.shape + (len(edges) - 1,)``: the mass per bin
        (Eq. mass_dist_cum differenced at the edges), non-negative, summing to
        ``frag_mass`` or less up to rounding (the sum of the differences can
        exceed it by an ulp or so).

    Examples
    --------
    >>> import dustmap
    >>> o = dustmap.outcome(1e-2, 1e-2, 1000.0, 0.15, 0.15)      # pp, F1 (Eq. mu_v_ag-ag, D15)
    >>> dustmap.LABELS[int(o.classification.label)], float(o.primary.frag_mass)
    ('F1', 0.02)
    >>> bins = dustmap.fragment_mass_in_bins(o.primary, [0.0, 1e-6, 1e-4, 1.0])
    >>> bool(abs(bins.sum() - 0.02) < 1e-17)
    True
    """
    e = np.asarray(edges, dtype=np.float64)
    if e.ndim != 1 or e.size < 2 or not np.all(np.isfinite(e)) or e[0] < 0 or np.any(np.diff(e) <= 0):
        raise ValueError("fragment_mass_in_bins: edges must be a 1-D increasing array of >= 2 finite masses >= 0 [g]")
    mf = np.asarray(products.frag_mass, dtype=np.float64)[..., None]  # a trailing axis against the edges
    largest = np.asarray(products.frag_largest, dtype=np.float64)[..., None]
    return np.diff(_below(mf, largest, float(products.frag_kappa), e), axis=-1)
