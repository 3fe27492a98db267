"""dustmap inside a DustPy simulation: :func:`configure`, :func:`install`, :func:`probabilities`.

Works on the simulation object only (``sim.grid``, ``sim.dust``, ``sim.ini``);
DustPy itself is never imported here.  DustPy facts it relies on (dustpy
1.0.9, docs/dustpy.md "What DustPy does"):

* ``sim.dust.p.frag`` and ``sim.dust.p.stick`` are (Nr, Nm, Nm) fields,
  updated as the group ``sim.dust.p`` right after ``sim.dust.kernel`` in the
  dust update order; the kernel enters the coagulation only as
  ``kernel * p.frag`` and ``kernel * p.stick`` (the rest bounces);
* only the interior cells 1 .. Nr-2 and the pairs j <= i with kernel > 0
  collide (the kernel is zero below ``SigmaFloor`` and in the boundary cells,
  where ``v.rel.tot`` may be NaN);
* the frag channel of a pair is erosion where
  ``sim.dust.coagulation.lf_ind[j, i] == j``, full fragmentation where it is
  ``i``; on erosion pairs ``coagulation.A[j, i] = (1 + X) m_j``;
* the coagulation matrices are built from ``sim.ini`` at ``initialize()``;
  ``sim.dust.fill`` is never evolved (no updater).
"""

from __future__ import annotations

import warnings

import numpy as np

from ..model.params import Params, load_params
from .coupling import Coupling, CouplingWarning

__all__ = ["configure", "install", "installed", "probabilities", "SimulationUpdater", "erosion_pairs", "excavated_mass"]


def _params(params) -> Params:
    return load_params() if params is None else params


def _initialized(sim) -> bool:
    return getattr(sim.dust.p, "frag", None) is not None and sim.dust.coagulation.lf_ind is not None


def configure(sim, params: Params | None = None, *, fragments: bool = True):
    """Set DustPy's initial-condition values that must agree with dustmap; call before ``sim.initialize()``.

    * ``sim.ini.dust.rhoMonomer = params.rho0``: DustPy's radius
      (3m / (4 pi rho_s fill))^(1/3) is then dustmap's radius of (m, phi = fill);
    * ``sim.ini.dust.erosionMassRatio = params.r_m``: DustPy's split into
      full fragmentation and erosion is then dustmap's similar/different-sized;
    * with ``fragments``, ``sim.ini.dust.fragmentDistribution = (lambda - 2) / 3``:
      DustPy's n(m) ~ m^xi of its fragments is dustmap's n(a) ~ a^lambda
      (Table 2, lambda = -1.4, xi = -1.133; DustPy's default -11/6 is lambda = -3.5).

    Returns ``sim``.  Raises RuntimeError if the simulation is already initialized
    (the coagulation matrices are built from these values at ``initialize()``).
    """
    p = _params(params)
    if _initialized(sim):
        raise RuntimeError("configure() must be called before sim.initialize(): DustPy builds its coagulation "
                           "matrices from sim.ini at initialize()")
    sim.ini.dust.rhoMonomer = float(p.rho0)
    sim.ini.dust.erosionMassRatio = float(p.r_m)
    if fragments:
        sim.ini.dust.fragmentDistribution = (float(p.lambda_frag) - 2.0) / 3.0
    return sim


def erosion_pairs(sim) -> np.ndarray:
    """(Nm, Nm) bool: True at [j, i], j < i, where the simulation's frag channel is erosion."""
    lf = np.asarray(sim.dust.coagulation.lf_ind)
    j, i = np.indices(lf.shape)
    return (j < i) & (lf == j)


def excavated_mass(sim) -> float:
    """DustPy's X as built into the matrices (``A[j, i] = (1 + X) m_j`` on erosion pairs)."""
    ero = erosion_pairs(sim)
    if not ero.any():
        return float(sim.ini.dust.excavatedMass)
    m = np.asarray(sim.grid.m, dtype=float)
    j = np.indices(ero.shape)[0]
    return float(np.median(np.asarray(sim.dust.coagulation.A)[ero] / m[j[ero]]) - 1.0)


def _check_agreement(sim, coupling: Coupling) -> None:
    """Warn where DustPy's set-up and dustmap's parameters disagree (radii, the fragmentation split)."""
    p = coupling.params
    rhos = np.asarray(sim.dust.rhos, dtype=float)
    if not np.allclose(rhos, p.rho0, rtol=1e-12, atol=0):
        warnings.warn(f"sim.dust.rhos = {rhos.min():g} .. {rhos.max():g} g/cm^3 but dustmap's rho0 = {p.rho0:g}: "
                      "DustPy's and dustmap's radii differ; call dustmap.dustpy.configure(sim) before "
                      "sim.initialize()", CouplingWarning, stacklevel=3)
    m = coupling.m
    j, i = np.indices((m.size, m.size))
    different = (j < i) & (m[i] > coupling.r_m * m[j])
    n = int((different != erosion_pairs(sim)).sum())
    if n:
        warnings.warn(f"DustPy's split into full fragmentation and erosion (erosionMassRatio = "
                      f"{sim.ini.dust.erosionMassRatio:g}) differs from dustmap's similar/different-sized "
                      f"(r_m = {p.r_m:g}) for {n} bin pairs; each pair keeps DustPy's channel (docs/dustpy.md)",
                      CouplingWarning, stacklevel=3)


class SimulationUpdater:
    """The updater of ``sim.dust.p`` that :func:`install` sets: both fields from a :class:`Coupling`.

    Calling it with the simulation computes p_stick and p_frag of the interior
    cells 1 .. Nr-2 (the boundary cells get 0, as DustPy's own updaters and
    its coagulation leave them) from ``sim.dust.fill`` and
    ``sim.dust.v.rel.tot``, for the pairs with ``kernel > 0`` if
    ``active_only``, and writes them into the two fields.
    """

    def __init__(self, coupling: Coupling, active_only: bool = True):
        self.coupling = coupling
        self.active_only = active_only

    def compute(self, sim):
        """(p_stick, p_frag), (Nr, Nm, Nm) each, for the simulation's current state."""
        nr, nm = int(sim.grid.Nr), self.coupling.m.size
        fill = np.broadcast_to(np.asarray(sim.dust.fill, dtype=float), (nr, nm))
        inner = slice(1, nr - 1)
        vrel = np.asarray(sim.dust.v.rel.tot, dtype=float)[inner]
        active = np.asarray(sim.dust.kernel)[inner] > 0 if self.active_only else None
        p_stick = np.zeros((nr, nm, nm))
        p_frag = np.zeros((nr, nm, nm))
        if nr > 2:
            p_stick[inner], p_frag[inner] = self.coupling(fill[inner], vrel, active, first_cell=1)
        return p_stick, p_frag

    def __call__(self, sim) -> None:
        p_stick, p_frag = self.compute(sim)
        sim.dust.p.stick[...] = p_stick
        sim.dust.p.frag[...] = p_frag


def _coupling(sim, params, r_m, options, prepared: bool) -> Coupling:
    if not _initialized(sim):
        raise RuntimeError("the simulation is not initialized: call sim.initialize() first")
    m = np.asarray(sim.grid.m, dtype=float)
    coupling = Coupling(m, _params(params), r_m, erosion=erosion_pairs(sim), excavated_mass=excavated_mass(sim),
                        prepared=prepared, **options)
    _check_agreement(sim, coupling)
    return coupling


def _check_order(sim) -> None:
    order = list(sim.dust.updateorder or [])
    if not ("kernel" in order and "p" in order and order.index("kernel") < order.index("p")):
        raise RuntimeError(f"active_only needs 'kernel' before 'p' in sim.dust's update order, got {order}")


def install(sim, params: Params | None = None, r_m: float | None = None, *, active_only: bool = True,
            update: bool = True, **options) -> Coupling:
    """Make dustmap the simulation's collision model: ``sim.dust.p`` is then updated from dustmap.

    Call after ``sim.initialize()`` (and :func:`configure` before it).  The
    group ``sim.dust.p`` gets a :class:`SimulationUpdater` as its updater and
    the fields' own updaters (DustPy's fragmentation-velocity model) are
    removed, so every ``sim.update()`` and every time step recomputes both
    fields from dustmap; the pairs are prepared once and again only when
    ``sim.dust.fill`` changes.

    Parameters
    ----------
    sim : dustpy.Simulation
    params, r_m : the dustmap parameter set and an r_m override (as :class:`Coupling`)
    active_only : bool
        Classify only the pairs with ``kernel > 0`` (the others do not
        collide); needs "kernel" before "p" in the dust update order (checked).
    update : bool
        Call ``sim.update()`` so that the fields hold dustmap's values at once.
    **options
        ``weighting``, ``b1_breakup``, ``domain`` of :class:`Coupling`.

    Returns
    -------
    Coupling
        Its ``stats`` fill as the simulation runs.

    Warns
    -----
    CouplingWarning
        If ``sim.dust.rhos`` differs from ``params.rho0`` or DustPy's
        erosion/full-fragmentation split differs from dustmap's r_m.
    """
    if active_only:
        _check_order(sim)
    coupling = _coupling(sim, params, r_m, options, prepared=True)
    sim.dust.p.frag.updater = None
    sim.dust.p.stick.updater = None
    sim.dust.p.updater = SimulationUpdater(coupling, active_only)
    if update:
        sim.update()
    return coupling


def installed(sim) -> Coupling | None:
    """The :class:`Coupling` that :func:`install` put into ``sim.dust.p``, or None (DustPy's own model)."""
    u = getattr(sim.dust.p, "updater", None)
    for attr in ("updater", "_func"):  # simframe wraps a callable: Heartbeat.updater -> Updater._func
        if isinstance(u, SimulationUpdater):
            break
        u = getattr(u, attr, None)
    return u.coupling if isinstance(u, SimulationUpdater) else None


def probabilities(m, fill=None, vrel=None, params: Params | None = None, r_m: float | None = None, *,
                  active=None, **options):
    """dustmap's DustPy p_stick and p_frag, of a simulation or of plain arrays.

    ``probabilities(sim)`` (an initialized DustPy simulation): the values
    :func:`install`'s updater would set now (the interior cells, the pairs
    with kernel > 0, DustPy's own erosion pairs and excavated mass).

    ``probabilities(m, fill, vrel)``: masses (Nm,), filling factors (Nr, Nm)
    and relative velocities (Nr, Nm, Nm) [CGS]; every cell given is computed;
    ``active`` (Nr, Nm, Nm) selects the colliding pairs; ``options`` are
    those of :class:`Coupling` (``erosion``, ``excavated_mass``,
    ``weighting``, ``b1_breakup``, ``domain``).

    Returns
    -------
    p_stick, p_frag : (Nr, Nm, Nm) arrays, symmetric in the last two axes, p_stick + p_frag <= 1.
    """
    if hasattr(m, "dust") and hasattr(m, "grid"):
        if fill is not None or vrel is not None or active is not None:
            raise TypeError("probabilities(sim) reads fill, vrel and the kernel from the simulation")
        return SimulationUpdater(_coupling(m, params, r_m, options, prepared=False)).compute(m)
    if fill is None or vrel is None:
        raise TypeError("probabilities(m, fill, vrel) needs the filling factors and the relative velocities")
    return Coupling(m, _params(params), r_m, prepared=False, **options)(fill, vrel, active)
