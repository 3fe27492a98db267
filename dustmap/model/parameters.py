"""The declaration of every model parameter, once: name, kind, CGS unit, bounds, meaning and source.

:class:`dustmap.model.params.Params` (the immutable parameter set), its
validation, the unit check of parameter files, ``dustmap params`` and the
``--set`` completion are all generated from :data:`PARAMETERS`.  Adding a
parameter is one line here plus its value in every shipped set
(``configs/*.yaml``); see docs/architecture.md, "add a parameter".
"""

from __future__ import annotations

import math
from dataclasses import dataclass

__all__ = ["ParamSpec", "PARAMETERS", "PARAM_SPECS", "POS"]

# bounds: (lo, hi, lo_inclusive, hi_inclusive)
POS = (0.0, math.inf, False, False)  # > 0
_FRAC = (0.0, 1.0, False, True)  # (0, 1]
_NEG = (-math.inf, 0.0, False, False)  # < 0
_NONNEG = (0.0, math.inf, True, False)  # >= 0
_GE1 = (1.0, math.inf, True, False)  # >= 1
_UNIT = (0.0, 1.0, True, True)  # [0, 1]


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
        (lo, hi, lo_inclusive, hi_inclusive) for floats.
    choices : tuple of str
        Allowed values of a choice.
    """

    name: str
    kind: str
    unit: str
    doc: str
    bounds: tuple = POS
    choices: tuple = ()


def _f(name, unit, doc, bounds=POS):
    return ParamSpec(name, "float", unit, doc, bounds)


#: Every parameter, in file order.
PARAMETERS: tuple[ParamSpec, ...] = (
    # Table 2: monomer-grain properties
    _f("a0", "cm", "monomer radius (Table 2)"),
    _f("m0", "g", "monomer mass (Table 2; used in the erosion laws, D4)"),
    _f("rho0", "g cm^-3", "monomer material density (Table 2)"),
    _f("E0", "erg", "surface energy term of Eq. S2_threshold (Table 2)"),
    _f("F_roll", "dyn", "rolling force (Table 2; E_roll = pi/2 a0 F_roll)"),
    # Table 2: aggregate properties
    _f("epsilon", "1", "coefficient of restitution (Table 2; D5)", _FRAC),
    _f("G", "dyn cm^-2", "shear modulus of Eq. S2_threshold (Table 2)"),
    _f("T", "dyn cm^-2", "tensile strength of Eq. centrifugal (Table 2)"),
    _f("phi_c", "1", "critical filling factor: porous below, compact at or above (Sect. 4)", _FRAC),
    _f("r_m", "1", "critical mass ratio: different-sized if m_t > r_m m_p (Table 2, Sect. 4)", _GE1),
    _f("gamma", "cm^2 s g^-1", "penetration coefficient, Eq. penetration_depth"),
    _f("E_t", "erg", "crater energy scale, Eq. S3_crater_volume"),
    _f("E_min", "erg", "minimum energy for deep penetration, Eq. S3_threshold_porous_2"),
    _f("phi_1", "1", "low-pressure filling factor, Eq. guettler_compr_curve", _FRAC),
    _f("phi_2", "1", "high-pressure filling factor, Eq. guettler_compr_curve", _FRAC),
    _f("Delta", "1", "width of the compression curve, Eq. guettler_compr_curve"),
    _f("p_m", "dyn cm^-2", "mid pressure of the compression curve, Eq. guettler_compr_curve"),
    _f("f_c", "1", "scale of phi_max, Eq. B1_phi_max_scale", _FRAC),
    _f("nu_0", "1", "e-folding collision number at 20 cm/s, Eq. weidling_ff_increase"),
    _f("lambda_frag", "1", "fragment size power-law index, n(a) ~ a^lambda (Sect. 3 F1)", (-4.0, 0.0, False, False)),
    # fixed numbers of the text
    _f("s1_energy_factor", "1", "hit-and-stick below this many E_roll (Sect. 3 S1)"),
    _f("v_frag", "cm s^-1", "fragmentation threshold, Eq. canonic_frag_threshold"),
    _f("v_erosion_porous", "cm s^-1", "erosion onset of a porous target (Sect. 3 F2)"),
    _f("v_erosion_compact", "cm s^-1", "erosion onset of a compact target, Eq. 25ms"),
    _f("erosion_porous_coeff", "1", "coefficient of Eq. mass_loss_erosion_porous (6/80)"),
    _f("erosion_compact_coeff", "1", "coefficient of Eq. mass_loss_erosion_compact (8/550)"),
    _f("erosion_mass_index", "1", "mass exponent of Eqs. mass_loss_erosion_porous/compact", _NONNEG),
    _f("v_erosion_ref", "cm s^-1", "reference velocity of the erosion laws (100 cm/s)"),
    _f("mu_v_ref", "cm s^-1", "reference velocity of Eqs. mu_v_exp and mu_v_ag-ag (100 cm/s)"),
    _f("mu_exp_index", "1", "exponent of Eq. mu_v_exp (porous projectile on solid target)", _NEG),
    _f("mu_agag_index", "1", "exponent of Eq. mu_v_ag-ag (aggregate-aggregate)", _NEG),
    _f("s4_transfer_fraction", "1", "fraction of m_p transferred in S4 (Sect. 2.2.1, 2.3 %)", (0.0, 1.0, True, False)),
    _f("compaction_factor", "1", "compaction of transferred mass in phi (Sects. 3, 5: 1.5)", _GE1),
    _f("p_frag_b1", "1", "breakup probability inside B1 (Sect. 3 B1)", _UNIT),
    _f("v_ref_weidling", "cm s^-1", "reference velocity of nu(v), Eq. weidling_ff_increase"),
    _f("nu_index", "1", "exponent of nu(v), Eq. weidling_ff_increase (-4/5)", _NEG),
    _f("f3_a", "1", "constant of Eqs. F3_vol_trans / F3_mass_trans"),
    _f("f3_b", "s cm^-1", "velocity slope of Eqs. F3_vol_trans / F3_mass_trans"),
    _f("ormel_exponent", "1", "exponent of Eq. porosity_S1 (Ormel et al. 2007)", _NONNEG),
    _f("pP_s2_mass_max", "g", "pP: S2 below this projectile mass (Sect. 4 pP)"),
    _f("pP_b2_mass_min", "g", "pP: B2 above this projectile mass (Sect. 4 pP)"),
    _f("pC_s4_mass_min", "g", "pC: S4 above 100 cm/s from this projectile mass (Sect. 4 pC)"),
    _f("exp4_mass_max", "g", "Exp 4 region: S2 with compaction up to this mass (Sect. 4 pC)"),
    _f("exp4_v_max", "cm s^-1", "Exp 4 region: up to this velocity (Sect. 4 pC)"),
    _f("exp18_p_stick", "1", "sticking probability inside the Exp 18 polygon (Sect. 4 pC)", _UNIT),
    ParamSpec("exp18_polygon_v", "floats", "cm s^-1", "Exp 18 polygon vertices, velocities (Sect. 2.2.2)"),
    ParamSpec("exp18_polygon_m", "floats", "g", "Exp 18 polygon vertices, masses (Sect. 2.2.2)"),
    # interpretations (docs/model.md)
    ParamSpec("s2_phi", "choice", "", "phi in E_cont of Eq. S2_threshold (D3)", choices=("min", "projectile", "target", "mean")),
    ParamSpec("b1_breakup_body", "choice", "", "body that breaks in a B1 breakup (D10)", choices=("weaker", "target", "projectile")),
    ParamSpec(
        "f3_transfer_basis", "choice", "", "reading of Eq. F3_mass_trans (D7)", choices=("compact_volume", "porous_mass")
    ),
)

#: name -> ParamSpec.
PARAM_SPECS: dict[str, ParamSpec] = {s.name: s for s in PARAMETERS}
