"""The collisions of one radial cell of a DustPy snapshot (``data0012.hdf5``): masses, velocities, filling factors, rates.

A DustPy HDF5 snapshot (written by its default ``hdf5writer``) holds the
state of a disk at one time.  The collisions of the radial cell that
contains a chosen radius are the pairs of mass bins j <= i with
``dust/kernel[r, j, i] > 0`` (DustPy fills only that triangle of the
kernel, of the interior cells, above ``SigmaFloor``), each with

* ``m1 = grid/m[j]``, ``m2 = grid/m[i]``, ``v = dust/v/rel/tot[r, j, i]``,
  ``phi1 = dust/fill[r, j]``, ``phi2 = dust/fill[r, i]``;
* its collision rate per unit disk area [cm^-2 s^-1]
  ``rate = dust/kernel[r, j, i] * n_j * n_i`` with ``n = dust/Sigma[r] / grid/m``
  (the kernel is vertically integrated and already holds the 1/2 of j = i);
* DustPy's own channels of the pair, ``dust/p/stick`` and ``dust/p/frag``.

h5py is imported only here, when a snapshot is read (``pip install
'dustmap[hdf5]'``).  Every problem is a :class:`SnapshotError` with a
one-line message naming the file.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .batch import BatchInputError

__all__ = ["AU", "SnapshotError", "CellCollisions", "read_cell", "is_snapshot_path", "SNAPSHOT_SUFFIXES"]

#: The astronomical unit [cm] (IAU 2012; DustPy's ``constants.au``).
AU = 1.495978707e13
#: File suffixes read as DustPy snapshots.
SNAPSHOT_SUFFIXES = (".hdf5", ".h5")
#: The datasets a snapshot must have: name -> (what it is, its dimensions).
_NEEDED = {
    "grid/m": ("Nm",),
    "grid/r": ("Nr",),
    "dust/Sigma": ("Nr", "Nm"),
    "dust/fill": ("Nr", "Nm"),
    "dust/kernel": ("Nr", "Nm", "Nm"),
    "dust/v/rel/tot": ("Nr", "Nm", "Nm"),
}


class SnapshotError(BatchInputError):
    """A file that cannot be read as a DustPy snapshot, or a radius outside it (one-line message)."""


def is_snapshot_path(source: str) -> bool:
    return Path(source).suffix.lower() in SNAPSHOT_SUFFIXES


@dataclass(frozen=True)
class CellCollisions:
    """The colliding pairs of one radial cell of a snapshot (1-D arrays over the pairs j <= i).

    Attributes
    ----------
    m1, m2, v, phi1, phi2 : the collisions (m1 = m_j <= m2 = m_i)
    rate : collision rate per unit area [cm^-2 s^-1]
    p_stick, p_frag : DustPy's channel probabilities of the pairs (NaN if the snapshot has none)
    j, i : the mass bins of each pair
    cell : the radial cell index; r_au, r_edges_au : its centre and edges [AU]
    t : the snapshot's time [s] (NaN if absent); rhos : its monomer density range (min, max) [g cm^-3]
    """

    m1: np.ndarray
    m2: np.ndarray
    v: np.ndarray
    phi1: np.ndarray
    phi2: np.ndarray
    rate: np.ndarray
    p_stick: np.ndarray
    p_frag: np.ndarray
    j: np.ndarray
    i: np.ndarray
    cell: int
    r_au: float
    r_edges_au: tuple[float, float]
    t: float
    rhos: tuple[float, float]

    def __len__(self) -> int:
        return int(self.m1.size)


def _h5py(source: str):
    try:
        import h5py
    except ImportError:
        raise SnapshotError(f"{source}: reading DustPy snapshots needs h5py: pip install 'dustmap[hdf5]'") from None
    return h5py


def _open(source: str):
    h5py = _h5py(source)
    path = Path(source)
    if not path.exists():
        raise SnapshotError(f"{source}: input file not found")
    if path.is_dir():
        raise SnapshotError(f"{source}: is a directory, not an input file")
    try:
        return h5py.File(path, "r")
    except OSError:
        raise SnapshotError(f"{source}: not an HDF5 file (expected a DustPy snapshot)") from None


def _read(source: str, h, name: str) -> np.ndarray | None:
    """Dataset ``name`` as float64, None if absent; a non-numeric one is an error."""
    if name not in h or not hasattr(h[name], "shape"):
        return None
    try:
        return np.asarray(h[name][()], dtype=float)
    except (TypeError, ValueError, OSError):
        raise SnapshotError(f"{source}: not a DustPy snapshot ({name} is not numeric)") from None


def _datasets(source: str, h) -> dict[str, np.ndarray]:
    """The needed datasets, their shapes checked against each other; the optional ones where usable."""
    out = {k: _read(source, h, k) for k in _NEEDED}
    missing = [k for k, x in out.items() if x is None]
    if missing:
        raise SnapshotError(f"{source}: not a DustPy snapshot (no {', '.join(missing)})")
    nr, nm = out["grid/r"].size, out["grid/m"].size
    size = {"Nr": nr, "Nm": nm}
    for k, dims in _NEEDED.items():
        want = tuple(size[d] for d in dims)
        if out[k].shape != want:
            raise SnapshotError(f"{source}: not a DustPy snapshot ({k} has shape {out[k].shape}, expected {want})")
    optional = {"grid/ri": (nr + 1,), "dust/p/stick": (nr, nm, nm), "dust/p/frag": (nr, nm, nm), "dust/rhos": (nr, nm), "t": ()}
    for k, want in optional.items():
        x = _read(source, h, k)
        out[k] = x if x is not None and x.shape == want else None
    return out


def _cell(source: str, d, radius_au: float) -> tuple[int, np.ndarray]:
    """The interior cell (1 .. Nr-2) whose edges hold ``radius_au``, and the cell edges [cm]."""
    r = d["grid/r"]
    ri = d["grid/ri"]
    if ri is None:
        ri = np.concatenate([[r[0]], 0.5 * (r[1:] + r[:-1]), [r[-1]]])
    lo, hi = ri[1] / AU, ri[-2] / AU
    if r.size < 3 or not (np.isfinite(radius_au) and lo <= radius_au <= hi):
        span = f"{lo:.4g} .. {hi:.4g} AU" if r.size >= 3 else "none: fewer than 3 cells"
        raise SnapshotError(f"{source}: radius {radius_au:g} AU lies outside the snapshot's interior cells ({span})")
    return int(min(max(np.searchsorted(ri, radius_au * AU, side="right") - 1, 1), r.size - 2)), ri


def read_cell(source: str, radius_au: float) -> CellCollisions:
    """The colliding pairs of the interior cell of snapshot ``source`` that contains ``radius_au``.

    Raises
    ------
    SnapshotError
        h5py missing, not an HDF5 file, not a DustPy snapshot (datasets or
        shapes), a radius outside the interior cells, or no colliding pair.
    """
    with _open(source) as h:
        d = _datasets(source, h)
    k, ri = _cell(source, d, float(radius_au))
    m = d["grid/m"]
    n = d["dust/Sigma"][k] / m
    j, i = np.triu_indices(m.size)
    kernel = d["dust/kernel"][k][j, i]
    go = kernel > 0
    if not go.any():
        raise SnapshotError(f"{source}: no colliding pairs in cell {k} (r = {d['grid/r'][k] / AU:.4g} AU)")
    j, i = j[go], i[go]
    nan = np.full(j.size, np.nan)
    ps, pf = (d[f"dust/p/{c}"][k][j, i] if d[f"dust/p/{c}"] is not None else nan for c in ("stick", "frag"))
    fill = d["dust/fill"][k]
    rhos = d["dust/rhos"][k] if d["dust/rhos"] is not None else nan[:1]
    return CellCollisions(
        m1=m[j], m2=m[i], v=d["dust/v/rel/tot"][k][j, i], phi1=fill[j], phi2=fill[i],
        rate=kernel[go] * n[j] * n[i], p_stick=ps, p_frag=pf, j=j, i=i, cell=k,
        r_au=float(d["grid/r"][k] / AU), r_edges_au=(float(ri[k] / AU), float(ri[k + 1] / AU)),
        t=float(d["t"]) if d["t"] is not None else np.nan,
        rhos=(float(np.min(rhos)), float(np.max(rhos))),
    )
