"""A small hand-made DustPy snapshot (needs h5py) for the census, overlay and snapshot-reader tests, and its fixture.

Three radial cells at 0.9, 1.0, 1.1 AU (edges 0.85 .. 1.15 AU), four mass
bins 1e-6, 1e-5, 1e-3, 1e-1 g, compact aggregates (fill 0.64).  Only the
interior cell 1 collides, and only the pairs of the bins 0 .. 2 (bin 3 is
empty: its kernel is zero, as DustPy's below the floor), each with kernel
1 cm^2/s and n = Sigma / m = 1e4, 1e2, 0.1 cm^-2, at velocities chosen for
their outcomes:

==========  =====  ======  ======  ==========================
pair        v      type    label   rate K n_j n_i [cm^-2/s]
==========  =====  ======  ======  ==========================
(0, 0)      1e-3   cc      S1      1e8
(0, 1)      1e-3   cc (D24) S1     1e6
(1, 1)      50     cc      B1      1e4
(0, 2)      500    cC      S4      1e3
(1, 2)      500    cC      S4      10
(2, 2)      1e3    cc      F1      0.01
==========  =====  ======  ======  ==========================
"""

from __future__ import annotations

import numpy as np
import pytest
from optional import needs

AU = 1.495978707e13
PAIRS = {(0, 0): 1e-3, (0, 1): 1e-3, (1, 1): 50.0, (0, 2): 500.0, (1, 2): 500.0, (2, 2): 1e3}
RATES = {(0, 0): 1e8, (0, 1): 1e6, (1, 1): 1e4, (0, 2): 1e3, (1, 2): 10.0, (2, 2): 0.01}
M = np.array([1e-6, 1e-5, 1e-3, 1e-1])


def snapshot_arrays() -> dict:
    nr, nm = 3, M.size
    sigma = np.zeros((nr, nm))
    sigma[1] = [1e-2, 1e-3, 1e-4, 0.0]
    kernel = np.zeros((nr, nm, nm))
    v = np.full((nr, nm, nm), 1.0)
    v[2] = np.nan  # as DustPy's outer boundary cell may be
    for (j, i), vel in PAIRS.items():
        kernel[1, j, i] = 1.0
        v[1, j, i] = v[1, i, j] = vel
    p = np.zeros((nr, nm, nm))
    p[1] = 0.25
    return {
        "grid/m": M, "grid/r": np.array([0.9, 1.0, 1.1]) * AU, "grid/ri": np.array([0.85, 0.95, 1.05, 1.15]) * AU,
        "grid/Nr": np.float64(nr), "grid/Nm": np.float64(nm), "t": np.float64(1000 * 365.25 * 86400),
        "dust/Sigma": sigma, "dust/fill": np.full((nr, nm), 0.64), "dust/rhos": np.full((nr, nm), 2.0),
        "dust/kernel": kernel, "dust/v/rel/tot": v, "dust/p/stick": p, "dust/p/frag": 0.5 * p,
    }


def write_snapshot(path, arrays=None, drop=(), extra=None) -> str:
    h5py = needs("h5py")
    arrays = dict(snapshot_arrays() if arrays is None else arrays)
    arrays.update(extra or {})
    with h5py.File(path, "w") as h:
        for k, x in arrays.items():
            if k not in drop:
                h.create_dataset(k, data=x)
    return str(path)



@pytest.fixture
def snapshot(tmp_path):
    """Path of the hand-made DustPy snapshot (skips without h5py); import it into a test module to use it."""
    return write_snapshot(tmp_path / "data0003.hdf5")
