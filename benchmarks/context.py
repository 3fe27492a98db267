"""What every benchmark receives: the configuration, the parameter set, the sample and the logger."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable

__all__ = ["Context"]


@dataclass
class Context:
    """One benchmark run.

    Attributes
    ----------
    cfg : dict
        Sizes and repeats (``run.FULL`` or ``run.QUICK``).
    params : dustmap.Params
    sample : tuple of ndarray
        ``m1, m2, v, phi1, phi2`` of ``cfg["n_classify"]`` collisions (:func:`benchmarks.common.make_sample`).
    quick : bool
    log : callable
    results : dict
        Results of the benchmarks run so far (a later benchmark may read an earlier one's).
    """

    cfg: dict
    params: object
    sample: tuple
    quick: bool
    log: Callable = print
    results: dict = field(default_factory=dict)
