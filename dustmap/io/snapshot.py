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
one-line message naming the file.  A hostile file is refused before it
costs anything: it must be a regular file (a FIFO would block); its datasets
must be stored in it (no soft or external links, no external or virtual
storage: DustPy's writer makes none, and they would open other files); the
shapes are checked before any data are read, the grid is at most
:data:`MAX_BINS` mass bins and :data:`MAX_CELLS` cells, and only the chosen
cell of the 2-D and 3-D datasets is read (a compressed dataset of zeros can
be gigabytes in memory and kilobytes on disk).  The grids must be finite,
positive and increasing; the cell's surface densities and kernel finite and
>= 0.  The optional ``dust/p/*`` are used only where they are probabilities.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import os
import stat

import numpy as np

from .batch import BatchInputError

__all__ = ["AU", "SnapshotError", "CellCollisions", "read_cell", "is_snapshot_path", "SNAPSHOT_SUFFIXES", "MAX_BINS", "MAX_CELLS"]

#: The astronomical unit [cm] (IAU 2012; DustPy's ``constants.au``).
AU = 1.495978707e13
#: File suffixes read as DustPy snapshots.
SNAPSHOT_SUFFIXES = (".hdf5", ".h5")
#: Largest grid read: mass bins (one cell's (Nm, Nm) kernel is then 32 MiB; DustPy's default grid has
#: 120 bins, 7 per decade from 1e-12 to 1e5 g) and radial cells.
MAX_BINS = 2048
MAX_CELLS = 1_000_000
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
    try:
        st = os.stat(source)
    except FileNotFoundError:
        raise SnapshotError(f"{source}: input file not found") from None
    except OSError as exc:
        raise SnapshotError(f"{source}: cannot read input ({exc.strerror or exc.__class__.__name__})") from None
    if stat.S_ISDIR(st.st_mode):
        raise SnapshotError(f"{source}: is a directory, not an input file")
    if not stat.S_ISREG(st.st_mode):  # a FIFO would block, a device is no snapshot
        raise SnapshotError(f"{source}: not a regular file (an HDF5 snapshot is read by seeking)")
    try:
        return h5py.File(source, "r")
    except OSError:
        raise SnapshotError(f"{source}: not an HDF5 file (expected a DustPy snapshot)") from None


class _Snapshot:
    """The datasets of an open snapshot, checked before anything is read."""

    def __init__(self, source: str, h, h5py):
        self.source, self.h, self.h5py = source, h, h5py

    def _bad(self, what: str) -> SnapshotError:
        return SnapshotError(f"{self.source}: not a DustPy snapshot ({what})")

    def dataset(self, name: str):
        """Dataset ``name``, None if absent (or a group); links and data stored elsewhere are errors."""
        h5py, parts = self.h5py, name.split("/")
        for k in range(1, len(parts) + 1):  # every component a hard link: no soft or external link
            sub = "/".join(parts[:k])
            try:
                link = self.h.get(sub, getlink=True)
            except (KeyError, OSError, RuntimeError, ValueError):
                raise self._bad(f"{sub} cannot be read") from None
            if link is None:
                return None
            if not isinstance(link, h5py.HardLink):
                kind = "an external" if isinstance(link, h5py.ExternalLink) else "a soft"
                raise self._bad(f"{sub} is {kind} link; a snapshot holds its data")
        try:
            ds = self.h[name]
        except (KeyError, OSError, RuntimeError, ValueError):
            raise self._bad(f"{name} cannot be read") from None
        if not isinstance(ds, h5py.Dataset):
            return None
        if ds.is_virtual or ds.external:
            raise self._bad(f"{name} is stored outside the file")
        if ds.dtype.kind not in "iuf":
            raise self._bad(f"{name} is not numeric")
        return ds

    def read(self, ds, sel=()) -> np.ndarray:
        """``ds[sel]`` as float64 (one-line error if it cannot be read, e.g. a missing filter)."""
        try:
            return np.asarray(ds[sel], dtype=float)
        except (OSError, RuntimeError, ValueError, TypeError, KeyError):
            raise self._bad(f"{ds.name.lstrip('/')} cannot be read") from None


def _grid(snap: _Snapshot, name: str, x) -> np.ndarray:
    if not (np.all(np.isfinite(x)) and np.all(x > 0) and np.all(np.diff(x) > 0)):
        raise snap._bad(f"{name} is not a finite, positive, increasing grid")
    return x


def _datasets(snap: _Snapshot) -> dict:
    """The needed datasets (h5py objects), their shapes checked against each other and the size limits;
    the optional ones where their shapes fit (else None)."""
    out = {k: snap.dataset(k) for k in _NEEDED}
    missing = [k for k, x in out.items() if x is None]
    if missing:
        raise snap._bad(f"no {', '.join(missing)}")
    if len(out["grid/r"].shape) != 1 or len(out["grid/m"].shape) != 1:
        k = "grid/r" if len(out["grid/r"].shape) != 1 else "grid/m"
        raise snap._bad(f"{k} has shape {out[k].shape}, expected one dimension")
    nr, nm = out["grid/r"].shape[0], out["grid/m"].shape[0]
    if nm > MAX_BINS or nr > MAX_CELLS:
        raise SnapshotError(f"{snap.source}: a grid of {nr} cells x {nm} mass bins is larger than dustmap reads "
                            f"({MAX_CELLS} cells, {MAX_BINS} bins)")
    size = {"Nr": nr, "Nm": nm}
    for k, dims in _NEEDED.items():
        want = tuple(size[d] for d in dims)
        if out[k].shape != want:
            raise snap._bad(f"{k} has shape {out[k].shape}, expected {want}")
    optional = {"grid/ri": (nr + 1,), "dust/p/stick": (nr, nm, nm), "dust/p/frag": (nr, nm, nm), "dust/rhos": (nr, nm), "t": ()}
    for k, want in optional.items():
        ds = snap.dataset(k)
        out[k] = ds if ds is not None and ds.shape == want else None
    return out


def _cell(source: str, r: np.ndarray, ri: np.ndarray | None, radius_au: float) -> tuple[int, np.ndarray]:
    """The interior cell (1 .. Nr-2) whose edges hold ``radius_au``, and the cell edges [cm]."""
    if ri is None:
        ri = np.concatenate([[r[0]], 0.5 * (r[1:] + r[:-1]), [r[-1]]])
    if r.size < 3:
        raise SnapshotError(f"{source}: radius {radius_au:g} AU lies outside the snapshot's interior cells (none: fewer than 3 cells)")
    lo, hi = ri[1] / AU, ri[-2] / AU
    if not (np.isfinite(radius_au) and lo <= radius_au <= hi):
        raise SnapshotError(f"{source}: radius {radius_au:g} AU lies outside the snapshot's interior cells ({lo:.4g} .. {hi:.4g} AU)")
    return int(min(max(np.searchsorted(ri, radius_au * AU, side="right") - 1, 1), r.size - 2)), ri


def _probabilities(x: np.ndarray) -> np.ndarray:
    """DustPy's p of the pairs, or NaN where they are not all probabilities (then not used)."""
    return x if np.all((x >= 0) & (x <= 1)) else np.full(x.size, np.nan)


def read_cell(source: str, radius_au: float) -> CellCollisions:
    """The colliding pairs of the interior cell of snapshot ``source`` that contains ``radius_au``.

    Raises
    ------
    SnapshotError
        h5py missing, not a regular HDF5 file, not a DustPy snapshot (datasets, links, shapes, grids,
        the cell's Sigma or kernel), a grid too large, a radius outside the interior cells, or no
        colliding pair.
    """
    with _open(source) as h:
        snap = _Snapshot(source, h, _h5py(source))
        d = _datasets(snap)
        m = _grid(snap, "grid/m", snap.read(d["grid/m"]))
        r = _grid(snap, "grid/r", snap.read(d["grid/r"]))
        ri = _grid(snap, "grid/ri", snap.read(d["grid/ri"])) if d["grid/ri"] is not None else None
        k, ri = _cell(source, r, ri, float(radius_au))
        cell = {name: snap.read(d[name], k) for name in ("dust/Sigma", "dust/fill", "dust/kernel", "dust/v/rel/tot")}
        opt = {name: snap.read(d[name], k) if d[name] is not None else None for name in ("dust/p/stick", "dust/p/frag", "dust/rhos")}
        t = snap.read(d["t"]) if d["t"] is not None else None
    j, i = np.triu_indices(m.size)
    kernel, sigma = cell["dust/kernel"][j, i], cell["dust/Sigma"]
    where = f"in cell {k} (r = {r[k] / AU:.4g} AU)"
    if not np.all(np.isfinite(sigma) & (sigma >= 0)):
        raise snap._bad(f"dust/Sigma {where} is not finite and >= 0")
    if not np.all(np.isfinite(kernel) & (kernel >= 0)):
        raise snap._bad(f"dust/kernel {where} is not finite and >= 0")
    go = kernel > 0
    if not go.any():
        raise SnapshotError(f"{source}: no colliding pairs {where}")
    n = sigma / m
    j, i = j[go], i[go]
    nan = np.full(j.size, np.nan)
    ps, pf = (_probabilities(opt[f"dust/p/{c}"][j, i]) if opt[f"dust/p/{c}"] is not None else nan for c in ("stick", "frag"))
    fill = cell["dust/fill"]
    rhos = opt["dust/rhos"] if opt["dust/rhos"] is not None else nan[:1]
    return CellCollisions(
        m1=m[j], m2=m[i], v=cell["dust/v/rel/tot"][j, i], phi1=fill[j], phi2=fill[i],
        rate=kernel[go] * n[j] * n[i], p_stick=ps, p_frag=pf, j=j, i=i, cell=k,
        r_au=float(r[k] / AU), r_edges_au=(float(ri[k] / AU), float(ri[k + 1] / AU)),
        t=float(t) if t is not None and np.isfinite(t) else np.nan,
        rhos=(float(np.min(rhos)), float(np.max(rhos))),
    )
