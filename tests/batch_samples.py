"""Batch-output test collisions: every type, mass ratios on and off the similar/different boundary, exact and random phi."""

import numpy as np


def sample(n, seed):
    """``m1, m2, v, phi1, phi2`` of ``n`` collisions (the first 20 at round velocities)."""
    rng = np.random.default_rng(seed)
    mp = 10 ** rng.uniform(-12, 2, n)
    ratio = 10 ** rng.choice([0.0, 0.5, 3.0, 7.0], n)
    phi = rng.choice([0.15, 0.3, 0.64, 0.9], (2, n))
    phi = np.where(rng.random((2, n)) < 0.5, phi, rng.uniform(0.01, 1.0, (2, n)))
    v = 10 ** rng.uniform(-4, 4, n)
    k = min(n, 20)
    v[:k] = ([1.0, 10.0, 100.0, 0.0001, 1e4, 2.5, 0.1, 0.3, 1e-3, 3e3] * 2)[:k]
    swap = rng.random(n) < 0.5
    m1, m2 = np.where(swap, mp * ratio, mp), np.where(swap, mp, mp * ratio)
    return m1, m2, v, phi[0], phi[1]
