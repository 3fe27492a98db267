"""Weighted collisions from a file, for ``dustmap census`` and ``dustmap map --overlay``: tables and DustPy snapshots.

Two kinds of input, one interface (:func:`weighted_chunks`):

* a **table** (CSV or .npz, as ``dustmap classify --input`` reads them):
  columns ``m1, m2, v, phi1, phi2`` and an optional ``weight`` column
  (finite, >= 0; without it every row weighs 1: the rows are events);
* a **DustPy snapshot** (``.hdf5``) and a radius [AU]: the colliding pairs of
  the cell that holds it (:mod:`dustmap.io.snapshot`), each weighted by its
  collision rate per unit area, kernel x n_j x n_i [cm^-2 s^-1].

``mass_weighted`` multiplies each weight by the projectile mass
min(m1, m2): a table's event counts become the projectile mass processed,
a snapshot's rates the mass rate of the projectiles [g cm^-2 s^-1].  The
chunks are classified with one vectorized :func:`dustmap.classify` call each
(:func:`dustmap.io.batch.evaluate_chunks`; a bad row is an error naming it).
On a snapshot's mass grid r_m is widened by
:data:`dustmap.dustpy.R_M_TOLERANCE` unless given, as the coupling does (D24).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Iterator

import numpy as np

from .batch import DEFAULT_CHUNK, BatchInputError, BatchReader, Chunk, evaluate_chunks, open_reader
from .snapshot import CellCollisions, is_snapshot_path, read_cell

__all__ = ["CollisionInput", "PairChunk", "weighted_chunks", "open_collisions", "radius_text", "take_census", "take_overlay"]

_YEAR = 365.25 * 86400.0


@dataclass
class PairChunk(Chunk):
    """The collisions of a snapshot cell as a batch chunk; rows are named by their bin pair."""

    pairs: tuple = ()

    def where(self, k: int) -> str:
        j, i = self.pairs
        return f"pair (j, i) = ({int(j[k])}, {int(i[k])})"


class _SnapshotReader(BatchReader):
    """One chunk: the colliding pairs of the cell."""

    def __init__(self, source: str, cell: CellCollisions):
        super().__init__(source)
        self.cell = cell

    def __iter__(self) -> Iterator[Chunk]:
        c = self.cell
        yield PairChunk(1, c.m1, c.m2, c.v, c.phi1, c.phi2, extra={"weight": c.rate}, pairs=(c.j, c.i))


@dataclass
class CollisionInput:
    """An opened collision file: its reader and what its weights mean.

    Attributes
    ----------
    source : str
    kind : "table" or "snapshot"
    reader : the batch reader of its chunks
    weight : what one unit of weight is (for the outputs' text and JSON)
    mass_weighted : bool
    cell : the snapshot cell's collisions (None for tables)
    r_m : the critical mass ratio to classify with (None: the parameter set's)
    """

    source: str
    kind: str
    reader: BatchReader
    weight: str
    mass_weighted: bool
    cell: CellCollisions | None = None
    r_m: float | None = None

    def describe(self) -> dict:
        """The input's description for JSON outputs (file, kind, weight; the snapshot's cell and time)."""
        d = {"file": self.source, "kind": self.kind, "weight": self.weight, "mass_weighted": self.mass_weighted}
        if self.cell is not None:
            c = self.cell
            d.update(cell=c.cell, r_au=c.r_au, r_edges_au=list(c.r_edges_au),
                     t_yr=None if not np.isfinite(c.t) else c.t / _YEAR, pairs=len(c))
        return d


def open_collisions(source: str, radius_au: float | None = None, mass_weighted: bool = False,
                    r_m: float | None = None, params=None, chunk_rows: int = DEFAULT_CHUNK) -> CollisionInput:
    """Open a table or a snapshot (which needs ``radius_au``); errors are :class:`BatchInputError` (one line)."""
    if is_snapshot_path(source):
        if radius_au is None:
            raise BatchInputError(f"{source}: a DustPy snapshot needs a radius (--radius AU)")
        cell = read_cell(source, radius_au)
        if r_m is None:
            from ..dustpy.coupling import grid_r_m
            from ..model.params import load_params

            r_m = grid_r_m((load_params() if params is None else params).r_m)
        unit = "g cm^-2 s^-1" if mass_weighted else "cm^-2 s^-1"
        what = "projectile mass rate" if mass_weighted else "collision rate"
        return CollisionInput(source, "snapshot", _SnapshotReader(source, cell),
                              f"{what} per unit disk area [{unit}], kernel x n_j x n_i", mass_weighted, cell, r_m)
    if radius_au is not None:
        raise BatchInputError(f"{source}: --radius is for DustPy snapshots (.hdf5), not for tables")
    reader = open_reader(source, chunk_rows, extra=("weight",))
    what = "the weight column, or 1 per row without one"
    return CollisionInput(source, "table", reader, what + (" x projectile mass [g]" if mass_weighted else ""),
                          mass_weighted, None, r_m)


def _weights(inp: CollisionInput, chunk: Chunk) -> np.ndarray:
    w = chunk.extra.get("weight")
    w = np.ones(len(chunk)) if w is None else np.asarray(w, dtype=float)
    bad = ~(np.isfinite(w) & (w >= 0))
    if bad.any():
        k = int(np.flatnonzero(bad)[0])
        raise BatchInputError(f"{inp.source}: {chunk.where(k)}: weight must be finite and >= 0, got {w[k]:g}")
    if inp.mass_weighted:
        w = w * np.minimum(chunk.m1, chunk.m2)
    return w


def weighted_chunks(inp: CollisionInput, params=None):
    """Yield ``(chunk, classification, weights)`` for each chunk of ``inp`` (one classify call each)."""
    for chunk, c in evaluate_chunks(inp.reader, params=params, r_m=inp.r_m):
        yield chunk, c, _weights(inp, chunk)


def take_census(inp: CollisionInput, params=None):
    """The :class:`~dustmap.maps.census.Census` of ``inp``'s collisions (and, for a snapshot, of DustPy's
    own channels of them).  Raises :class:`BatchInputError` for a bad row."""
    from ..maps.census import Census

    census = Census()
    for _, c, w in weighted_chunks(inp, params):
        census.add(c, w)
        if inp.cell is not None and not np.isnan(inp.cell.p_stick).any():  # a snapshot: one chunk, its pairs
            census.add_channels(w, inp.cell.p_stick, inp.cell.p_frag)
    return census


def take_overlay(inp: CollisionInput, params=None, settings=None, bins=None):
    """The :class:`~dustmap.maps.overlay.Overlay` of ``inp``'s collisions on the axes of ``settings``."""
    from ..maps.overlay import DEFAULT_BINS, Overlay

    overlay = Overlay(settings, DEFAULT_BINS if bins is None else bins)
    for _, c, w in weighted_chunks(inp, params):
        overlay.add(c, w)
    return overlay


def radius_text(inp: CollisionInput) -> str:
    """'at 0.996 AU (cell 1, t = 1000 yr)' for a snapshot, '' for a table."""
    if inp.cell is None:
        return ""
    c = inp.cell
    t = "" if not np.isfinite(c.t) else f", t = {c.t / _YEAR:.4g} yr"
    return f"at {c.r_au:.4g} AU (cell {c.cell}{t})"

