"""DustPy with the Güttler et al. (2010) collision model: is there a bouncing barrier? (issue 11)

A small disk (12 radial cells, 0.5 .. 3 AU, masses 1e-12 .. 1e2 g at 5 bins
per decade, 3000 yr) is run three times:

* **default**: DustPy's own collision model (fragmentation above v_frag = 1 m/s,
  sticking below; filling factor 1);
* **porous**: dustmap's model (``dustmap.dustpy.install``), filling factor 0.15;
* **compact**: dustmap's model, filling factor 0.64.

DustPy never evolves the filling factor, so each dustmap run keeps its
aggregates porous or compact throughout (no compaction, docs/dustpy.md).
All three use dustmap's monomer density (rho0 = 2 g/cm^3), so that a mass is
the same size in all.  The script writes figures/dustpy_bouncing_barrier.png
(size distributions at ~1 AU at the end, and the largest size a_99 at ~1 AU
against time) and prints what happened, with the census of the last
snapshot's collisions at 1 AU (``dustmap census``).

    python examples/dustpy_bouncing_barrier.py              # ~2-4 minutes on 2 cores
    python examples/dustpy_bouncing_barrier.py --keep DIR   # keep the snapshots (DIR/<model>/data*.hdf5)

Needs ``pip install dustpy h5py`` (DustPy builds from source with gfortran).
"""

from __future__ import annotations

import argparse
import os
import sys
import tempfile
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

os.environ.setdefault("OMP_NUM_THREADS", "1")

import numpy as np  # noqa: E402

REPO = Path(__file__).resolve().parents[1]
FIGURE = REPO / "figures" / "dustpy_bouncing_barrier.png"
MODELS = {"default": None, "porous": 0.15, "compact": 0.64}
DISK = dict(Nr=12, rmin_au=0.5, rmax_au=3.0, mmin=1e-12, mmax=1e2, Nmbpd=5, t_end_yr=3e3, n_snapshots=13)
COLOURS = {"default": "0.35", "porous": "#1f77b4", "compact": "#d62728"}


def make_sim(model: str, datadir: Path):
    """An initialized DustPy simulation of ``model`` writing its snapshots into ``datadir``."""
    from dustpy import Simulation
    from dustpy import constants as c

    import dustmap
    import dustmap.dustpy

    params = dustmap.load_params()
    sim = Simulation()
    sim.verbosity = 0
    g = sim.ini.grid
    g.Nr, g.rmin, g.rmax = DISK["Nr"], DISK["rmin_au"] * c.au, DISK["rmax_au"] * c.au
    g.mmin, g.mmax, g.Nmbpd = DISK["mmin"], DISK["mmax"], DISK["Nmbpd"]
    fill = MODELS[model]
    if fill is None:
        sim.ini.dust.rhoMonomer = params.rho0  # the same material, DustPy's own collision model
    else:
        dustmap.dustpy.configure(sim, params)  # rhoMonomer, erosionMassRatio, fragment distribution
    sim.initialize()
    coupling = None
    if fill is not None:
        sim.dust.fill[...] = fill
        coupling = dustmap.dustpy.install(sim, params)
    sim.t.snapshots = np.geomspace(10.0, DISK["t_end_yr"], DISK["n_snapshots"]) * c.year
    sim.writer.datadir = str(datadir)
    sim.writer.overwrite = True
    sim.writer.verbosity = 0
    sim.writer.dumping = False
    return sim, coupling


def run(model: str, datadir: str) -> dict:
    """Run one model; its timings and the coupling's numbers."""
    t0 = time.perf_counter()
    sim, coupling = make_sim(model, Path(datadir))
    sim.run()
    out = {"model": model, "seconds": time.perf_counter() - t0, "datadir": datadir}
    if coupling is not None:
        s = coupling.stats
        out.update(coupling_seconds=s.seconds, calls=s.calls, preparations=s.preparations, clipped=s.clipped)
    return out


def read(datadir: str, radius_au: float = 1.0) -> dict:
    """Time, sizes and surface densities of the cell nearest ``radius_au`` from a run's snapshots."""
    import h5py

    t, a, sigma = [], [], []
    for f in sorted(Path(datadir).glob("data*.hdf5")):
        with h5py.File(f, "r") as h:
            r = h["grid/r"][()] / 1.495978707e13
            k = int(np.argmin(np.abs(r - radius_au)))
            t.append(h["t"][()] / (365.25 * 86400))
            a.append(h["dust/a"][k])
            sigma.append(h["dust/Sigma"][k])
            m = h["grid/m"][()]
    return {"t": np.array(t), "a": np.array(a), "sigma": np.array(sigma), "m": m, "r": float(r[k]),
            "last": str(f)}


def quantile_size(a, sigma, q: float) -> float:
    """Size of the bin in which the cumulative mass fraction passes ``q``."""
    cum = np.cumsum(sigma) / sigma.sum()
    return float(a[min(int(np.searchsorted(cum, q)), a.size - 1)])


def census(snapshot: str, radius_au: float = 1.0) -> dict:
    """Shares of the mass-weighted collision rate at ``radius_au`` (``dustmap census --mass-weighted``)."""
    from dustmap.io.collisions import open_collisions, take_census

    return take_census(open_collisions(snapshot, radius_au, mass_weighted=True)).shares()


def draw(fig, data: dict) -> dict:
    """Size distributions at the end (left) and a_99 against time (right) at ~1 AU, onto a bare Figure."""
    ax1 = fig.add_axes((0.08, 0.17, 0.39, 0.73))
    ax2 = fig.add_axes((0.58, 0.17, 0.39, 0.73))
    for model, d in data.items():
        dlog = np.log10(d["m"][1] / d["m"][0])  # bin width in log10 m
        lab = model if MODELS[model] is None else f"dustmap, {model} (phi = {MODELS[model]:g})"
        if model == "default":
            lab = "DustPy default (v_frag = 1 m/s, phi = 1)"
        ax1.loglog(d["a"][-1], d["sigma"][-1] / dlog, color=COLOURS[model], label=lab, lw=1.4)
        a99 = [quantile_size(a, s, 0.99) for a, s in zip(d["a"], d["sigma"])]
        ax2.loglog(d["t"], a99, "o-", ms=3, color=COLOURS[model], label=lab, lw=1.2)
    r = next(iter(data.values()))["r"]
    t_end = next(iter(data.values()))["t"][-1]
    ax1.set_ylim(1e-6, 1e4)
    ax1.set_xlabel("particle radius a [cm]")
    ax1.set_ylabel(r"$\sigma$ [g cm$^{-2}$ per dex in mass]")
    ax1.set_title(f"size distributions at {r:.2f} AU, t = {t_end:.0f} yr", fontsize=9)
    ax2.set_xlabel("t [yr]")
    ax2.set_ylabel(r"$a_{99}$ [cm] (99 % of the mass in smaller grains)")
    ax2.set_title(f"largest size at {r:.2f} AU", fontsize=9)
    ax1.legend(fontsize=7, loc="upper right", frameon=False)
    fig.text(0.5, 0.015, "DustPy 12 cells 0.5-3 AU, masses 1e-12-1e2 g; dustmap: Güttler et al. (2010) Table 2, "
             "filling factors held fixed (DustPy does not evolve them)", ha="center", fontsize=6.5, color="0.3")
    return {"sizes": ax1, "largest": ax2}


def report(data: dict, runs: dict) -> None:
    """Print what happened at ~1 AU."""
    for model, d in data.items():
        a50 = quantile_size(d["a"][-1], d["sigma"][-1], 0.5)
        a99 = quantile_size(d["a"][-1], d["sigma"][-1], 0.99)
        top = d["sigma"][-1][-3:].sum() / d["sigma"][-1].sum()
        s = census(d["last"])
        top2 = ", ".join(f"{k} {100 * x:.3g} %" for k, x in sorted(s["outcomes"].items(), key=lambda kv: -kv[1])[:2])
        if MODELS[model] is None:  # DustPy's own model: its own channels, and what dustmap would call them
            top2 = f"DustPy stick {100 * s['dustpy']['stick']:.3g} %, frag {100 * s['dustpy']['frag']:.3g} % (dustmap: {top2})"
        shares = top2
        run_ = runs[model]
        extra = "" if "calls" not in run_ else (f"; coupling {run_['coupling_seconds']:.1f} s in {run_['calls']} updates, "
                                                f"pairs prepared {run_['preparations']}x")
        print(f"{model:8s} at {d['r']:.2f} AU, t = {d['t'][-1]:.0f} yr: a_50 = {a50 * 1e4:.0f} um, a_99 = {a99 * 1e4:.0f} um, "
              f"{top:.1e} of the mass in the top 3 bins; mass-weighted collision rate: {shares} "
              f"(run {run_['seconds']:.0f} s{extra})")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--keep", metavar="DIR", default=None, help="keep the snapshots in DIR/<model>/")
    ap.add_argument("-o", "--output", default=str(FIGURE), help="figure file (default: %(default)s)")
    args = ap.parse_args(argv)
    tmp = None if args.keep else tempfile.TemporaryDirectory(prefix="dustmap_dustpy_")
    root = Path(args.keep or tmp.name)
    t0 = time.perf_counter()
    with ProcessPoolExecutor(max_workers=2) as pool:  # the two dustmap runs take longest: start them first
        futures = {m: pool.submit(run, m, str(root / m)) for m in ("porous", "compact", "default")}
        runs = {m: f.result() for m, f in futures.items()}
    data = {m: read(runs[m]["datadir"]) for m in MODELS}
    from matplotlib.figure import Figure

    from dustmap.io.atomic import AtomicOutput

    fig = Figure(figsize=(9.0, 3.8), dpi=130)
    draw(fig, data)
    with AtomicOutput(args.output, open_file=False) as out:
        fig.savefig(out.path, format=Path(args.output).suffix[1:] or "png", metadata={"Software": None})
    report(data, runs)
    print(f"wrote {args.output} ({time.perf_counter() - t0:.0f} s in all)")
    if tmp is not None:
        tmp.cleanup()
    return 0


if __name__ == "__main__":
    sys.exit(main())
