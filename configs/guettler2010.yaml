# dustmap parameter set: Güttler et al. (2010), A&A 513, A56 ("Paper I").
#
# Every entry has a value, its unit (CGS; "1" for dimensionless) and the place
# in the paper it comes from.  Table 2 values first, then the fixed numbers the
# text states.  Interpretations (choices) are explained in docs/model.md.
#
# Number syntax: dustmap reads YAML 1.2-style decimal numbers only ("1e-4",
# "1.0e-4", "010" = 10); YAML 1.1 forms such as octal, sexagesimal ("1:30"),
# "1_000" or ".inf" stay text and are rejected (dustmap/io/yamlfile.py).
schema: dustmap-params/1
name: guettler2010
description: Table 2 of Güttler et al. (2010) plus the fixed numbers of Sects. 2-5.

parameters:
  # ---- Table 2: monomer-grain properties --------------------------------
  a0:      {value: 0.75e-4, unit: cm, source: "Table 2 (a0 = 0.75 um)"}
  m0:      {value: 3.18e-12, unit: g, source: "Table 2 (4/3 pi a0^3 rho0 would give 3.53e-12 g; docs/model.md D4)"}
  rho0:    {value: 2.0, unit: g cm^-3, source: "Table 2"}
  E0:      {value: 2.2e-8, unit: erg, source: "Table 2 (Blum & Wurm 2000; Poppe et al. 2000)"}
  F_roll:  {value: 1.0e-4, unit: dyn, source: "Table 2 (Heim et al. 1999)"}
  # ---- Table 2: aggregate properties ------------------------------------
  epsilon: {value: 0.05, unit: "1", source: "Table 2 (Sect. 2.1 quotes 0.2 for central collisions; docs/model.md D5)"}
  G:       {value: 6320.0, unit: dyn cm^-2, source: "Table 2; Sect. 3 S2 (geometric mean of 4000 and 10000)"}
  T:       {value: 1.0e4, unit: dyn cm^-2, source: "Table 2 (Blum & Schraepler 2004)"}
  phi_c:   {value: 0.40, unit: "1", source: "Table 2; Sect. 4 (critical filling factor)"}
  r_m:     {value: 10.0, unit: "1", source: "Table 2 gives 10-1000; Sect. 4; Paper II uses 10, 100, 1000"}
  gamma:   {value: 8.3e-3, unit: cm^2 s g^-1, source: "Table 2; Eq. penetration_depth"}
  E_t:     {value: 3.5e4, unit: erg, source: "Table 2; Eq. S3_crater_volume"}
  E_min:   {value: 3.1e-2, unit: erg, source: "Table 2; Eq. S3_threshold_porous_2"}
  phi_1:   {value: 0.12, unit: "1", source: "Table 2; Eq. guettler_compr_curve"}
  phi_2:   {value: 0.58, unit: "1", source: "Table 2; Eq. guettler_compr_curve"}
  Delta:   {value: 0.58, unit: "1", source: "Table 2; Eq. guettler_compr_curve"}
  p_m:     {value: 1.3e4, unit: dyn cm^-2, source: "Table 2; Eq. guettler_compr_curve"}
  f_c:     {value: 0.79, unit: "1", source: "Table 2; Eq. B1_phi_max_scale"}
  nu_0:    {value: 850.0, unit: "1", source: "Table 2; Eq. weidling_ff_increase (Weidling et al. 2009)"}
  lambda_frag: {value: -1.4, unit: "1", source: "Table 2; Sect. 3 F1 (size distribution n(a) ~ a^lambda)"}

  # ---- fixed numbers stated in the text ----------------------------------
  s1_energy_factor: {value: 5.0, unit: "1", source: "Sect. 3 S1: hit-and-stick below 5 E_roll"}
  v_frag:  {value: 100.0, unit: cm s^-1, source: "Eq. canonic_frag_threshold"}
  v_erosion_porous:  {value: 350.0, unit: cm s^-1, source: "Sect. 3 F2 (v_er >= 350 cm/s)"}
  v_erosion_compact: {value: 2500.0, unit: cm s^-1, source: "Eq. 25ms"}
  erosion_porous_coeff:  {value: 0.075, unit: "1", source: "Eq. mass_loss_erosion_porous (6/80)"}
  erosion_compact_coeff: {value: 0.014545454545454545, unit: "1", source: "Eq. mass_loss_erosion_compact (8/550)"}
  erosion_mass_index:    {value: 0.092, unit: "1", source: "Eqs. mass_loss_erosion_porous/compact"}
  v_erosion_ref: {value: 100.0, unit: cm s^-1, source: "Eqs. mass_loss_erosion_porous/compact (v / 100 cm/s)"}
  mu_v_ref:      {value: 100.0, unit: cm s^-1, source: "Eqs. mu_v_exp and mu_v_ag-ag (v / 100 cm/s)"}
  mu_exp_index:  {value: -1.1, unit: "1", source: "Eq. mu_v_exp (Exp 17, porous projectile on solid target)"}
  mu_agag_index: {value: -0.31, unit: "1", source: "Eq. mu_v_ag-ag (aggregate-aggregate)"}
  s4_transfer_fraction: {value: 0.023, unit: "1", source: "Sect. 2.2.1 / Sect. 3 S4 (2.3 % of m_p)"}
  compaction_factor:    {value: 1.5, unit: "1", source: "Sects. 3 (S2, S4, B2, F3) and 5: transferred mass at 1.5 phi"}
  p_frag_b1:     {value: 1.0e-4, unit: "1", source: "Sect. 3 B1 (Weidling et al. 2009)"}
  v_ref_weidling: {value: 20.0, unit: cm s^-1, source: "Eq. weidling_ff_increase (nu(v) = nu_0 (v / 20 cm/s)^-4/5)"}
  nu_index:      {value: -0.8, unit: "1", source: "Eq. weidling_ff_increase (exponent -4/5)"}
  f3_a:          {value: 0.59, unit: "1", source: "Eqs. F3_vol_trans and F3_mass_trans"}
  f3_b:          {value: 6.3e-4, unit: s cm^-1, source: "Eqs. F3_vol_trans and F3_mass_trans"}
  ormel_exponent: {value: 0.425, unit: "1", source: "Eq. porosity_S1 (Ormel et al. 2007)"}
  pP_s2_mass_max: {value: 1.0e-4, unit: g, source: "Sect. 4 pP (S2 for m_p < 1e-4 g, Exp 6)"}
  pP_b2_mass_min: {value: 0.1, unit: g, source: "Sect. 4 pP (B2 for m_p > 0.1 g)"}
  pC_s4_mass_min: {value: 1.6e-4, unit: g, source: "Sect. 4 pC (S4 above 100 cm/s for m_p >= 1.6e-4 g)"}
  exp4_mass_max:  {value: 8.0e-10, unit: g, source: "Sect. 4 pC (Exp 4 S2 with compaction up to 8e-10 g)"}
  exp4_v_max:     {value: 200.0, unit: cm s^-1, source: "Sect. 4 pC (up to 200 cm/s, Exps 4 and 18)"}
  exp18_p_stick:  {value: 0.5, unit: "1", source: "Sect. 4 pC (striped region, P_stick = 0.5)"}
  exp18_polygon_v: {value: [100.0, 70.0, 800.0, 200.0, 200.0, 17.0], unit: cm s^-1, source: "Sect. 2.2.2 (Exp 18 polygon vertices, velocities)"}
  exp18_polygon_m: {value: [1.6e-4, 5.0e-7, 1.0e-7, 8.0e-10, 1.0e-8, 1.0e-8], unit: g, source: "Sect. 2.2.2 (Exp 18 polygon vertices, masses)"}

  # ---- documented interpretations (docs/model.md) -------------------------
  s2_phi:           {value: min, unit: "", source: "docs/model.md D3: phi in E_cont of Eq. S2_threshold (min|projectile|target|mean)"}
  b1_breakup_body:  {value: weaker, unit: "", source: "docs/model.md D10: body that breaks in B1 with P_frag (weaker|target|projectile)"}
  f3_transfer_basis: {value: porous_mass, unit: "", source: "docs/model.md D7: Eq. F3_mass_trans as printed (porous_mass) or per compact-body volume (compact_volume)"}
