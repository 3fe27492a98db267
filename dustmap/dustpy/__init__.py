"""dustmap as the collision model of DustPy (issue 11): p_stick and p_frag from the Güttler et al. (2010) model.

Three lines in a DustPy script::

    import dustmap.dustpy
    dustmap.dustpy.configure(sim)        # before sim.initialize(): rhoMonomer, erosionMassRatio, fragments
    sim.initialize(); dustmap.dustpy.install(sim)   # after: sim.dust.p from dustmap at every step

Or the probabilities alone, of a simulation or of plain arrays::

    p_stick, p_frag = dustmap.dustpy.probabilities(sim)
    p_stick, p_frag = dustmap.dustpy.probabilities(m, fill, vrel, params)

Nothing here imports DustPy (it is never a dependency of dustmap).  The
mapping of the nine outcomes onto DustPy's stick / frag / bounce channels,
what DustPy cannot represent and the checks are documented in
docs/dustpy.md; the model-level decision in docs/model.md D24.
"""

from __future__ import annotations

from .coupling import DOMAIN_POLICIES, R_M_TOLERANCE, Coupling, CouplingStats, CouplingWarning
from .mapping import B1_BREAKUP, WEIGHTINGS
from .simulation import SimulationUpdater, configure, erosion_pairs, excavated_mass, install, installed, probabilities

__all__ = [
    "configure",
    "install",
    "installed",
    "probabilities",
    "Coupling",
    "CouplingStats",
    "CouplingWarning",
    "SimulationUpdater",
    "erosion_pairs",
    "excavated_mass",
    "WEIGHTINGS",
    "B1_BREAKUP",
    "DOMAIN_POLICIES",
    "R_M_TOLERANCE",
]
