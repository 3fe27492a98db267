"""dustmap: the Güttler et al. (2010) laboratory-based dust-collision model.

Library entry points::

    from dustmap import classify, outcome, load_params
    c = classify(m1, m2, v, phi1, phi2)      # types and outcome labels, vectorized
    o = outcome(m1, m2, v, phi1, phi2)       # plus products of every outcome
    d = draw(o, rng)                         # one outcome per collision, drawn (Monte Carlo codes)
    fragment_mass_in_bins(d.products, edges) # a fragment population on a mass grid (Eq. mass_dist_cum)
    pairs = Pairs(m1, m2, phi1, phi2)        # fixed pairs, new velocities each step
    c = pairs.classify(v)                    # == classify(m1, m2, v, phi1, phi2)

Units are CGS (g, cm s^-1).  The model and every interpretation of the paper
are documented in ``docs/model.md``; the package layout in
``docs/architecture.md``.  Maps are in :mod:`dustmap.maps`, drawing in
:mod:`dustmap.plot`; neither is imported here (no matplotlib on import).
"""

from .model.classify import Classification, InputError, classify
from .model.collision_types import TYPES
from .model.outcomes import GROWTH, LABELS, OUTCOMES
from .model.params import ParameterError, Params, available_params, load_params
from .model.products import Products

__version__ = "0.1.0"

__all__ = [
    "classify",
    "outcome",
    "draw",
    "fragment_mass_in_bins",
    "fragment_mass_below",
    "Pairs",
    "load_params",
    "available_params",
    "Params",
    "Classification",
    "Outcome",
    "Products",
    "Draw",
    "InputError",
    "ParameterError",
    "TYPES",
    "LABELS",
    "GROWTH",
    "OUTCOMES",
    "__version__",
]


#: Names imported on first use (PEP 562), not by ``import dustmap``: the CLI's ``classify`` needs none
#: of them, ``outcome`` only the first two (start-up, benchmarks/startup.py).
_LAZY = {
    "outcome": "outcome",
    "Outcome": "outcome",
    "draw": "draw",
    "Draw": "draw",
    "fragment_mass_in_bins": "fragments",
    "fragment_mass_below": "fragments",
    "Pairs": "pairs",
}


def __getattr__(name):
    module = _LAZY.get(name)
    if module is None:
        raise AttributeError(f"module 'dustmap' has no attribute {name!r}")
    import importlib

    value = getattr(importlib.import_module(f".model.{module}", __name__), name)
    globals()[name] = value  # found directly from now on
    return value


def __dir__():
    return sorted(set(globals()) | set(__all__))

