"""cProfile breakdowns of classify, outcome, one panel and ``dustmap map --all`` (for docs/performance.md)."""

from __future__ import annotations

import contextlib
import io
import os
import tempfile

import dustmap
from dustmap.maps import MapSettings, compute_panel

from benchmarks.common import profile
from benchmarks.context import Context

__all__ = ["CLASSIFY_STAGES", "MAP_STAGES", "OUTCOME_STAGES", "run"]

CLASSIFY_STAGES = {
    "input validation (validate_inputs)": ("classify.py", "validate_inputs"),
    "projectile/target order (order_bodies)": ("collision_types.py", "order_bodies"),
    "collision type (collision_type)": ("collision_types.py", "collision_type"),
    "sort by type (argsort)": ("~", "<method 'argsort' of 'numpy.ndarray' objects>"),
    "thresholds and rule cascades (evaluate_panel)": ("panels.py", "evaluate_panel"),
    "growth colours (label_growth)": ("panels.py", "label_growth"),
    "breakup body (breakup_is_target)": ("products.py", "breakup_is_target"),
}
MAP_STAGES = {
    "exact geometry of the eight panels (exact_all)": ("panel.py", "exact_all"),
    "label anchors (polylabel)": ("anchors.py", "polylabel"),
    "experiment boxes and numbers (experiment_artists)": ("experiments.py", "experiment_artists"),
    "rendering and PNG encoding (savefig)": ("figure.py", "savefig"),
}
OUTCOME_STAGES = {
    "classification (classify)": ("classify.py", "classify"),
    "products (compute_products)": ("outcome.py", "_fill"),
}


def _map_all_profile() -> dict:
    from dustmap.cli import main as cli_main

    with tempfile.TemporaryDirectory(prefix="dustmap-map-") as d:

        def _map():
            with contextlib.redirect_stdout(io.StringIO()):
                cli_main(["map", "--all", "-o", os.path.join(d, "all.png")], prog_name="dustmap", standalone_mode=False)

        return {
            "what": "`dustmap map --all -o all.png` in-process (start-up excluded; the rest includes importing matplotlib)",
            **profile(_map, stages=MAP_STAGES),
        }


def run(ctx: Context) -> dict:
    """Profiles of ``classify`` and ``outcome`` on up to 1e6 collisions, the slowest panel, and (full mode) ``map --all``."""
    p, sample = ctx.params, ctx.sample
    nprof = min(1_000_000, sample[0].size)
    no = min(nprof, ctx.cfg["n_outcome"])
    psample = [x[:nprof] for x in sample]
    osample = [x[:no] for x in sample]
    slow = ctx.results["panels"]["slowest"]
    s = MapSettings(resolution=ctx.cfg["panel_res"])
    out = {
        "classify": {"n": nprof, "what": f"dustmap.classify on {nprof:.0e} collisions of the sample", **profile(lambda: dustmap.classify(*psample, p), stages=CLASSIFY_STAGES)},
        "outcome": {"n": no, "what": f"dustmap.outcome on {no:.0e} collisions", **profile(lambda: dustmap.outcome(*osample, p), stages=OUTCOME_STAGES)},
        "panel": {"what": f"compute_panel('{slow}') at {ctx.cfg['panel_res']} x {ctx.cfg['panel_res']}", **profile(lambda: compute_panel(slow, p, s))},
    }
    if not ctx.quick:
        out["map_all"] = _map_all_profile()
    return out
