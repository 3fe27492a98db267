"""A CI-sized DustPy run: one cell at 1 AU, no radial transport, gas frozen (imported by the DustPy tests only).

The box: Nr = 3 (one interior cell at 0.996 AU, 0.9 .. 1.1 AU), masses
1e-12 .. 1e2 g (dustmap's domain) at 4 bins per decade, DustPy's defaults
otherwise.  Radial transport is switched off -- the dust's drift velocity
and diffusivity held at 0 while the relative velocities keep the physical
radial drift -- and the gas is frozen (its integration instruction removed,
the time step from the dust alone; with one interior cell the gas outer
boundary would otherwise shrink the time step to ~1e-95 s).  Then the dust
mass of the interior cell changes only by the coagulation, and is
conserved to round-off.
"""

from __future__ import annotations

import numpy as np

BOX = dict(Nr=3, rmin=0.9, rmax=1.1, mmin=1e-12, mmax=1e2, Nmbpd=4)


def freeze_transport(sim) -> None:
    """No radial transport of dust, no gas evolution; collision velocities unchanged."""
    from dustpy import std

    def vrel_rad_physical(s):
        vr = std.dust_f.vrad(s.dust.St, s.dust.v.driftmax, s.gas.v.rad)
        return std.dust_f.vrel_radial_drift(vr)

    sim.dust.v.rel.rad.updater = vrel_rad_physical
    sim.dust.v.rad.updater = None
    sim.dust.v.rad[...] = 0.0
    sim.dust.D.updater = None
    sim.dust.D[...] = 0.0
    sim.integrator.instructions = [i for i in sim.integrator.instructions if i.Y is not sim.gas.Sigma]
    sim.t.updater = lambda s: s.t.cfl * (std.dust.dt(s) or 1e100)
    sim.update()


def make_box(fill=None, params=None, **options):
    """An initialized box; ``fill`` None: DustPy's own model, else dustmap with that filling factor."""
    from dustpy import Simulation
    from dustpy import constants as c

    import dustmap
    import dustmap.dustpy as dd

    p = dustmap.load_params() if params is None else params
    sim = Simulation()
    sim.verbosity = 0
    g = sim.ini.grid
    g.Nr, g.rmin, g.rmax = BOX["Nr"], BOX["rmin"] * c.au, BOX["rmax"] * c.au
    g.mmin, g.mmax, g.Nmbpd = BOX["mmin"], BOX["mmax"], BOX["Nmbpd"]
    if fill is None:
        sim.ini.dust.rhoMonomer = p.rho0  # the same material, DustPy's own collision model
    else:
        dd.configure(sim, p)
    sim.initialize()
    freeze_transport(sim)
    coupling = None
    if fill is not None:
        sim.dust.fill[...] = fill
        coupling = dd.install(sim, p, **options)
    sim.writer = None
    return sim, coupling


def box_mass(sim) -> float:
    """Dust mass of the interior cell [g]."""
    return float((np.asarray(sim.dust.Sigma)[1:-1].sum(axis=1) * np.asarray(sim.grid.A)[1:-1]).sum())


def run_box(sim, t_end_yr: float, n: int = 4) -> list[dict]:
    """Run to ``t_end_yr`` in ``n`` log-spaced stops; the size distribution of the cell at each stop."""
    from dustpy import constants as c

    out = []
    for t in np.geomspace(t_end_yr / 10 ** (n - 1), t_end_yr, n):
        sim.t.snapshots = [t * c.year]
        sim.run()
        out.append({"t_yr": float(sim.t) / c.year, "sigma": np.array(sim.dust.Sigma[1]), "mass": box_mass(sim)})
    return out
