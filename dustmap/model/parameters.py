"""The declaration of every model parameter, once: name, kind, CGS unit, bounds, meaning and source.

:class:`dustmap.model.params.Params` (the immutable parameter set), its
validation, the unit check of parameter files, ``dustmap params`` and the
``--set`` completion are all generated from :data:`PARAMETERS`.  Adding a
parameter is one line here, with the finite range the model computes in
(docs/model.md, "Accepted parameter ranges"; swept by
tests/model/test_param_sweep.py), plus its value in every shipped set
(``configs/*.yaml``); see docs/architecture.md, "add a parameter".
"""

from __future__ import annotations

import math
from dataclasses import dataclass

__all__ = ["ParamSpec", "PARAMETERS", "PARAM_SPECS", "ORDERED_PAIRS", "POS"]

# bounds: (lo, hi, lo_inclusive, hi_inclusive).  Every float parameter has a
# finite range inside which the whole model computes (no overflow, division by
# zero, NaN or inf over the supported collision domain; docs/model.md D23 and
# "Accepted parameter ranges", tested by tests/model/test_param_sweep.py).
POS = (0.0, math.inf, False, False)  # > 0: the default of ParamSpec.bounds, used by no parameter
_UNIT = (0.0, 1.0, True, True)  # [0, 1]
_VEL = (1e-3, 1e6, True, True)  # velocity thresholds and reference velocities [cm/s]
_MASS = (1e-20, 1e5, True, True)  # mass limits of the panel rules [g]
_EXPONENT = (-4.0, 0.0, True, False)  # negative velocity exponents of mu(v)


def _range(lo: float, hi: float) -> tuple:
    """Closed bounds [lo, hi]."""
    return (lo, hi, True, True)


@dataclass(frozen=True)
class ParamSpec:
    """Declaration of one parameter.

    Attributes
    ----------
    name : str
    kind : str
        ``"float"``, ``"floats"`` (a list of >= 3 positive numbers) or ``"choice"``.
    unit : str
        CGS unit as written in parameter files (``"1"``: dimensionless;
        ``""``: a choice).
    doc : str
        Meaning and the place in the paper (or docs/model.md decision).
    bounds : tuple
        (lo, hi, lo_inclusive, hi_inclusive): the accepted range of a
        ``"float"``, and of every element of a ``"floats"`` list; finite for
        every parameter (docs/model.md, "Accepted parameter ranges").
    choices : tuple of str
        Allowed values of a choice.
    """

    name: str
    kind: str
    unit: str
    doc: str
    bounds: tuple = POS
    choices: tuple = ()


def _f(name, unit, doc, bounds):
    return ParamSpec(name, "float", unit, doc, bounds)


#: Every parameter, in file order.
PARAMETERS: tuple[ParamSpec, ...] = (
    # Table 2: monomer-grain properties
    _f("a0", "cm", "monomer radius (Table 2)", _range(1e-7, 1e-2)),
    _f("m0", "g", "monomer mass (Table 2; used in the erosion laws, D4)", _range(1e-22, 1e-3)),
    _f("rho0", "g cm^-3", "monomer material density (Table 2)", _range(0.1, 30.0)),
    _f("E0", "erg", "surface energy term of Eq. S2_threshold (Table 2)", _range(1e-12, 1e-4)),
    _f("F_roll", "dyn", "rolling force (Table 2; E_roll = pi/2 a0 F_roll)", _range(1e-8, 1.0)),
    # Table 2: aggregate properties
    _f("epsilon", "1", "coefficient of restitution (Table 2; D5)", _range(1e-3, 1.0)),
    _f("G", "dyn cm^-2", "shear modulus of Eq. S2_threshold (Table 2)", _range(1.0, 1e12)),
    _f("T", "dyn cm^-2", "tensile strength of Eq. centrifugal (Table 2)", _range(1e-3, 1e10)),
    _f("phi_c", "1", "critical filling factor: porous below, compact at or above (Sect. 4)", _range(0.05, 0.95)),
    _f("r_m", "1", "critical mass ratio: different-sized if m_t > r_m m_p (Table 2, Sect. 4)", _range(1.0, 1e5)),
    _f("gamma", "cm^2 s g^-1", "penetration coefficient, Eq. penetration_depth", _range(1e-6, 10.0)),
    _f("E_t", "erg", "crater energy scale, Eq. S3_crater_volume", _range(1.0, 1e10)),
    _f("E_min", "erg", "minimum energy for deep penetration, Eq. S3_threshold_porous_2", _range(1e-8, 1e4)),
    # phi_1 < phi_2 (ORDERED_PAIRS): each range is open at the end the other one closes
    _f("phi_1", "1", "low-pressure filling factor, Eq. guettler_compr_curve", (0.01, 1.0, True, False)),
    _f("phi_2", "1", "high-pressure filling factor, Eq. guettler_compr_curve", (0.01, 1.0, False, True)),
    _f("Delta", "1", "width of the compression curve, Eq. guettler_compr_curve", _range(0.01, 10.0)),
    _f("p_m", "dyn cm^-2", "mid pressure of the compression curve, Eq. guettler_compr_curve", _range(1.0, 1e10)),
    _f("f_c", "1", "scale of phi_max, Eq. B1_phi_max_scale", _range(0.01, 1.0)),
    _f("nu_0", "1", "e-folding collision number at 20 cm/s, Eq. weidling_ff_increase", _range(1.0, 1e6)),
    _f("lambda_frag", "1", "fragment size power-law index, n(a) ~ a^lambda (Sect. 3 F1)", (-4.0, 0.0, False, False)),
    # fixed numbers of the text
    _f("s1_energy_factor", "1", "hit-and-stick below this many E_roll (Sect. 3 S1)", _range(0.1, 100.0)),
    _f("v_frag", "cm s^-1", "fragmentation threshold, Eq. canonic_frag_threshold", _VEL),
    _f("v_erosion_porous", "cm s^-1", "erosion onset of a porous target (Sect. 3 F2)", _VEL),
    _f("v_erosion_compact", "cm s^-1", "erosion onset of a compact target, Eq. 25ms", _VEL),
    _f("erosion_porous_coeff", "1", "coefficient of Eq. mass_loss_erosion_porous (6/80)", _range(1e-6, 10.0)),
    _f("erosion_compact_coeff", "1", "coefficient of Eq. mass_loss_erosion_compact (8/550)", _range(1e-6, 10.0)),
    _f("erosion_mass_index", "1", "mass exponent of Eqs. mass_loss_erosion_porous/compact", _range(0.0, 1.0)),
    _f("v_erosion_ref", "cm s^-1", "reference velocity of the erosion laws (100 cm/s)", _VEL),
    _f("mu_v_ref", "cm s^-1", "reference velocity of Eqs. mu_v_exp and mu_v_ag-ag (100 cm/s)", _VEL),
    _f("mu_exp_index", "1", "exponent of Eq. mu_v_exp (porous projectile on solid target)", _EXPONENT),
    _f("mu_agag_index", "1", "exponent of Eq. mu_v_ag-ag (aggregate-aggregate)", _EXPONENT),
    _f("s4_transfer_fraction", "1", "fraction of m_p transferred in S4 (Sect. 2.2.1, 2.3 %)", (0.0, 1.0, True, False)),
    _f("compaction_factor", "1", "compaction of transferred mass in phi (Sects. 3, 5: 1.5)", _range(1.0, 10.0)),
    _f("p_frag_b1", "1", "breakup probability inside B1 (Sect. 3 B1)", _UNIT),
    _f("v_ref_weidling", "cm s^-1", "reference velocity of nu(v), Eq. weidling_ff_increase", _VEL),
    _f("nu_index", "1", "exponent of nu(v), Eq. weidling_ff_increase (-4/5)", (-2.0, 0.0, True, False)),
    _f("f3_a", "1", "constant of Eqs. F3_vol_trans / F3_mass_trans", _range(1e-3, 10.0)),
    _f("f3_b", "s cm^-1", "velocity slope of Eqs. F3_vol_trans / F3_mass_trans", _range(1e-8, 1.0)),
    _f("ormel_exponent", "1", "exponent of Eq. porosity_S1 (Ormel et al. 2007)", _range(0.0, 1.0)),
    # pP_s2_mass_max < pP_b2_mass_min (ORDERED_PAIRS): open at the end the other one closes
    _f("pP_s2_mass_max", "g", "pP: S2 below this projectile mass (Sect. 4 pP)", (1e-20, 1e5, True, False)),
    _f("pP_b2_mass_min", "g", "pP: B2 above this projectile mass (Sect. 4 pP)", (1e-20, 1e5, False, True)),
    _f("pC_s4_mass_min", "g", "pC: S4 above 100 cm/s from this projectile mass (Sect. 4 pC)", _MASS),
    _f("exp4_mass_max", "g", "Exp 4 region: S2 with compaction up to this mass (Sect. 4 pC)", _MASS),
    _f("exp4_v_max", "cm s^-1", "Exp 4 region: up to this velocity (Sect. 4 pC)", _VEL),
    _f("exp18_p_stick", "1", "sticking probability inside the Exp 18 polygon (Sect. 4 pC)", _UNIT),
    ParamSpec("exp18_polygon_v", "floats", "cm s^-1", "Exp 18 polygon vertices, velocities (Sect. 2.2.2)", _VEL),
    ParamSpec("exp18_polygon_m", "floats", "g", "Exp 18 polygon vertices, masses (Sect. 2.2.2)", _MASS),
    # interpretations (docs/model.md)
    ParamSpec("s2_phi", "choice", "", "phi in E_cont of Eq. S2_threshold (D3)", choices=("min", "projectile", "target", "mean")),
    ParamSpec("b1_breakup_body", "choice", "", "body that breaks in a B1 breakup (D10)", choices=("weaker", "target", "projectile")),
    ParamSpec(
        "f3_transfer_basis", "choice", "", "reading of Eq. F3_mass_trans (D7)", choices=("compact_volume", "porous_mass")
    ),
)

#: name -> ParamSpec.
PARAM_SPECS: dict[str, ParamSpec] = {s.name: s for s in PARAMETERS}

#: (smaller, larger): pairs of parameters whose values must be strictly ordered
#: (checked by :mod:`dustmap.model.params`); each range of a pair is open at the
#: end its partner's range closes, so every accepted value has a valid partner.
ORDERED_PAIRS: tuple[tuple[str, str], ...] = (
    ("phi_1", "phi_2"),  # Eq. guettler_compr_curve rises from phi_1 to phi_2
    ("pP_s2_mass_max", "pP_b2_mass_min"),  # the striped pP band; P_stick divides by log10 of their ratio
)
