# dustmap experiment table: Table 1 (tab:experiments) of Güttler et al. (2010),
# A&A 513, A56 ("Paper I"), the 19 laboratory experiments behind the maps.
#
# Units: projectile mass m [g], collision velocity v [cm s^-1].  Every row of
# Table 1 is one entry of `rows` (Exp 3, 5 and 9 have two rows, Exp 6 three).
# `reference` is the LaTeX source of the table's reference cell, verbatim
# (continuation lines of Exp 1 and 3 joined by one space).  The two macros it
# uses expand (paper preamble) to
#   \heisselmann = "D. Hei{\ss}elmann et al. (in prep.)"      (Exp 9)
#   \schraepler  = "R. Schr{\"a}pler \& J. Blum (in prep.)"   (Exp 12)
# `microgravity` is column 4 of Table 1 ("yes" -> true, "no" -> false).
#
# Line style (READING-GUIDE ambiguity 11).  Sect. 4 says only "The dashed and
# dotted boxes in Fig. [colored_regimes] mark the mass and velocity ranges of
# the experiments from Table [experiments]" and never says what tells them
# apart.  DECISION: line: dashed = microgravity experiment (Table 1 column 4
# "yes"), line: dotted = ground-based experiment ("no").  REASON: the only
# other statement about a box style is Sect. 2.2.2 on Exp 18 -- "The dotted
# box is just a rough borderline showing for which parameters the
# experiments were performed as it will also be used in
# Sect. [collision_regimes]" -- and Exp 18 is ground-based ("no"), which
# this rule reproduces; the microgravity column is the only two-valued
# property of Table 1.  (tests/test_experiments.py checks line vs column 4.)
#
# Panels: the panel paragraphs of Sect. 4 (\pp: ... \pC:) name the
# experiments of each panel; `panels` below quotes the sentence(s) for each
# panel, and every experiment's own `panels` list must agree with it (the
# loader checks this).  Where the paragraph's number and citation disagree
# (cP, pC) both experiments are kept; see the panel entries.
#
# Number syntax: dustmap reads YAML 1.2-style decimal numbers only
# (dustmap/io/yamlfile.py); this file writes "1.0e-4" / "1000.0".
schema: dustmap-experiments/1
name: guettler2010-table1
description: >-
  Table 1 of Güttler et al. (2010): projectile mass range [g], collision
  velocity range [cm/s], outcomes, microgravity flag and reference of the 19
  laboratory experiments; panels from the Sect. 4 panel paragraphs; line
  style dashed = microgravity, dotted = ground-based (ambiguity 11, decided
  from Sect. 2.2.2 calling the ground-based Exp 18 range "the dotted box").

panels:
  pp:
    experiments: [1, 2, 3, 5, 9, 11]
    source: >-
      Sect. 4, \pp: "In addition to the omnipresent \Sa\ regime, which is
      backed by experiments 1 -- 3 in Table \ref{tab:experiments}, [...]
      Bouncing (B1) and fragmentation (F1) in this regime are well tested by
      experiments 5, 9, and 11 in Table \ref{tab:experiments}."
  pP:
    experiments: [4, 6, 12, 13, 14]
    source: >-
      Sect. 4, \pP: "The same collisional outcome (but with compaction of the
      projectile) was found for collisions of small aggregates
      \citep[experiment 4 in Table \ref{tab:experiments}]{BlumWurm:2000}.
      \citet{LangkowskiEtal:2008} (experiment 6) found the S2 collisional
      outcome for projectile masses [...]"; "For even higher velocities, we
      have erosion of the porous aggregate (F2), defined by the threshold
      velocity in Eq. \ref{eq:mass_loss_erosion_porous} and based on
      experiments 12 -- 14 in Table \ref{tab:experiments}."
  cc:
    experiments: []
    source: >-
      Sect. 4, \cc: "Our knowledge about collisions between similar-sized,
      compact dust aggregates is rather limited." No experiment number is
      named; \citet{BlumMuench:1993} (Exp 5, phi = 0.35 < phi_c, i.e.
      porous) is cited only as an analogy ("we assume a similar behavior
      also for aggregates with higher porosity"), so no box is drawn here.
  cC:
    experiments: [12]
    source: >-
      Sect. 4, \cC: "Based on experiment 12, we have an \Fb\ limit for
      velocities higher than $2\,500$~\cms\ (Eq. \ref{eq:25ms})."
  cp:
    experiments: [19]
    source: >-
      Sect. 4, \cp and \pc: "Collisions at high velocities are confirmed by
      experiment 19 in this regime."
  pc:
    experiments: [19]
    source: >-
      Sect. 4, \cp and \pc: "Collisions at high velocities are confirmed by
      experiment 19 in this regime." (one paragraph for both panels)
  cP:
    experiments: [7, 8, 12, 13, 14]
    source: >-
      Sect. 4, \cP: "While small collision energies lead to \Sa\, higher
      energies result in \Bb\ \citep[Exp. 8,][]{BlumWurm:2008}. This region
      is confined by the \Sc\ threshold velocity as defined in
      Eq. \ref{eq:S3_threshold_compact}, based on experiment 7
      \citep{GuettlerEtal:2009a}. At even higher velocities above 350~\cms\
      (Eq. \ref{eq:mass_loss_erosion_porous}), we get erosion of the target
      aggregate as seen in experiments 12 -- 14." Note: the numbers and
      citations are swapped (Table 1: Exp 7 = BlumWurm:2008, Exp 8 =
      GuettlerEtal:2009a); both 7 and 8 are kept either way.
  pC:
    experiments: [4, 9, 10, 15, 16, 17, 18]
    source: >-
      Sect. 4, \pC: "The existence of the B1 bouncing region has been shown
      in experiments 9 and 10 \citep[\heisselmannpar;][]{WeidlingEtal:2009}.
      For higher velocities and masses above $1.6 \cdot 10^{-4}$~g we assume
      a fragmentation threshold of 100~\cms\ with mass transfer to the target
      (S4), as seen in experiment 16 (Sect. \ref{sec:new_exp_1}). For lower
      masses, the odd-shaped box of experiment 18 is a direct input from
      Sect. \ref{sec:new_exp_2} [...] For lower masses, experiment 4 showed
      \Sb\ with a restructuring (compaction) of the projectile." Exp 16 is
      named and Sect. new_exp_1 is Exp 17 (which sets the 1.6e-4 g edge), so
      both are kept. Exp 15 is not named in the paragraph; it is included
      because it is the other S4 experiment onto a compact target (Sect. 2.1:
      "a projectile of intermediate porosity and a compressed dust target";
      Sect. 3: S4 "was already described by \citet{WurmEtal:2005b}").

experiments:
  - id: 1
    panels: [pp]
    rows:
      - {m_min: 7.2e-12, m_max: 7.2e-9, v_min: 0.1, v_max: 1.0, outcomes: [S1]}
    microgravity: true
    reference: '\citet{BlumEtal:1998, BlumEtal:2002}, \citet{WurmBlum:1998}'
    line: dashed
    note: Hit-and-stick growth by relative sedimentation (Sect. 2.1).

  - id: 2
    panels: [pp]
    rows:
      - {m_min: 7.2e-12, m_max: 2.0e-10, v_min: 10.0, v_max: 50.0, outcomes: [S1]}
    microgravity: true
    reference: '\citet{WurmBlum:1998}'
    line: dashed
    note: Hit-and-stick growth driven by gas turbulence (Sect. 2.1).

  - id: 3
    panels: [pp]
    rows:
      - {m_min: 3.5e-12, m_max: 3.5e-10, v_min: 0.02, v_max: 0.17, outcomes: [S1]}
      - {m_min: 1.0e-12, m_max: 1.0e-10, v_min: 0.04, v_max: 0.46, outcomes: [S1]}
    microgravity: true
    reference: '\citet{BlumEtal:2000}, \citet{KrauseBlum:2004}'
    line: dashed
    note: Hit-and-stick growth by Brownian motion (Sect. 2.1); two table rows.

  - id: 4
    panels: [pP, pC]
    rows:
      - {m_min: 1.2e-10, m_max: 4.3e-10, v_min: 7.0, v_max: 1000.0, outcomes: [S2]}
    microgravity: true
    reference: '\citet{BlumWurm:2000}'
    line: dashed
    note: >-
      Fractal aggregates onto a solid or dusty target, sticking with
      restructuring (Sect. 2.1).

  - id: 5
    panels: [pp]
    rows:
      - {m_min: 2.0e-3, m_max: 7.0e-3, v_min: 15.0, v_max: 390.0, outcomes: [B1, F1]}
      - {m_min: 1.0e-5, m_max: 1.0e-4, v_min: 15.0, v_max: 390.0, outcomes: [B1, F1]}
    microgravity: true
    reference: '\citet{BlumMuench:1993}'
    line: dashed
    note: >-
      ZrSiO4 aggregates, phi = 0.35; bouncing below, fragmentation above
      100 cm/s (Sect. 2.1).

  - id: 6
    panels: [pP]
    rows:
      - {m_min: 1.0e-6, m_max: 1.0e-4, v_min: 10.0, v_max: 170.0, outcomes: [S2, S3]}
      - {m_min: 1.0e-4, m_max: 3.0e-3, v_min: 50.0, v_max: 200.0, outcomes: [B2, S2, S3]}
      - {m_min: 2.5e-5, m_max: 3.0e-3, v_min: 200.0, v_max: 300.0, outcomes: [S3]}
    microgravity: true
    reference: '\citet{LangkowskiEtal:2008}'
    line: dashed
    note: Porous projectiles onto 2.5 cm porous targets, Bremen drop tower (Sect. 2.1).

  - id: 7
    panels: [cP]
    rows:
      - {m_min: 1.0e-3, m_max: 3.0e-2, v_min: 20.0, v_max: 300.0, outcomes: [S3]}
    microgravity: true
    reference: '\citet{BlumWurm:2008}'
    line: dashed
    note: mm-sized glass bead penetrating a porous target (Sect. 2.1).

  - id: 8
    panels: [cP]
    rows:
      - {m_min: 1.0e-3, m_max: 3.2e-2, v_min: 16.0, v_max: 89.0, outcomes: [S3]}
    microgravity: false
    reference: '\citet{GuettlerEtal:2009a}'
    line: dotted
    note: Solid 1-3 mm projectiles into a phi = 0.15 target, penetration depth (Sect. 2.1).

  - id: 9
    panels: [pp, pC]
    rows:
      - {m_min: 1.0e-3, m_max: 1.0e-2, v_min: 10.0, v_max: 40.0, outcomes: [B1]}
      - {m_min: 1.0e-3, m_max: 1.0e-2, v_min: 5.0, v_max: 20.0, outcomes: [B1]}
    microgravity: true
    reference: '\heisselmann'
    line: dashed
    note: >-
      \heisselmann = D. Heisselmann, H.J. Fraser & J. Blum (in prep.). Sect.
      2.1: aggregate-aggregate collisions at v = 40 cm/s (row 1, pp) and
      onto a compact phi = 0.24 target at v = 20 cm/s (row 2, pC); the
      row-to-panel pairing is a reading, both rows are kept on both panels.

  - id: 10
    panels: [pC]
    rows:
      - {m_min: 2.0e-3, m_max: 5.0e-3, v_min: 1.0, v_max: 30.0, outcomes: [B1]}
    microgravity: false
    reference: '\citet{WeidlingEtal:2009}'
    line: dotted
    note: >-
      Repeated collisions with a solid target; the only experiment not done
      at low gas pressure (Sect. 2.1).

  - id: 11
    panels: [pp]
    rows:
      - {m_min: 1.6e-4, m_max: 3.4e-2, v_min: 320.0, v_max: 570.0, outcomes: [F1]}
    microgravity: true
    reference: '\citet{Lammel:2008}'
    line: dashed

  - id: 12
    panels: [pP, cC, cP]
    rows:
      - {m_min: 3.5e-15, m_max: 3.5e-15, v_min: 1500.0, v_max: 6000.0, outcomes: [F2]}
    microgravity: false
    reference: '\schraepler'
    line: dotted
    note: >-
      Single mass 3.5e-15 g (m_min = m_max), kept exactly as printed: it lies
      below the maps' 1e-12 g lower limit, so the box falls off the panels.
      It is a stream of single monomers (Sect. 2.1), whose mass is ~3.5e-12 g
      (Table 2: m0 = 3.18e-12 g); 3.5e-15 may be a misprint. \schraepler =
      R. Schraepler & J. Blum (in prep.).

  - id: 13
    panels: [pP, cP]
    rows:
      - {m_min: 0.2, m_max: 0.3, v_min: 1650.0, v_max: 3750.0, outcomes: [F2]}
    microgravity: false
    reference: '\citet{WurmEtal:2005a}'
    line: dotted

  - id: 14
    panels: [pP, cP]
    rows:
      - {m_min: 0.2, m_max: 0.3, v_min: 350.0, v_max: 2150.0, outcomes: [F2]}
    microgravity: true
    reference: '\citet{ParaskovEtal:2007}'
    line: dashed
    note: Drop-tower impacts into loose dust targets (Sect. 2.1).

  - id: 15
    panels: [pC]
    rows:
      - {m_min: 0.39, m_max: 0.39, v_min: 600.0, v_max: 2400.0, outcomes: [S4]}
    microgravity: false
    reference: '\citet{WurmEtal:2005b}'
    line: dotted
    note: >-
      Single projectile mass 0.39 g (m_min = m_max): the box degenerates to a
      line in mass. Not named in the Sect. 4 pC paragraph; see panels.pC.

  - id: 16
    panels: [pC]
    rows:
      - {m_min: 4.0e-7, m_max: 5.0e-5, v_min: 700.0, v_max: 850.0, outcomes: [S4]}
    microgravity: false
    reference: '\citet{TeiserWurm:2009b}'
    line: dotted

  - id: 17
    panels: [pC]
    rows:
      - {m_min: 1.6e-4, m_max: 2.0e-2, v_min: 100.0, v_max: 1000.0, outcomes: [S4]}
    microgravity: false
    reference: 'Sect. \ref{sec:new_exp_1}'
    line: dotted
    note: New experiment (Sect. 2.2.1), porous projectiles onto a glass plate.

  - id: 18
    panels: [pC]
    rows:
      - {m_min: 1.0e-9, m_max: 1.0e-4, v_min: 10.0, v_max: 1000.0, outcomes: [B1, S2, S4]}
    microgravity: false
    reference: 'Sect. \ref{sec:new_exp_2}'
    line: dotted
    note: >-
      New experiment (Sect. 2.2.2). The row is "the dotted box"; the polygon
      (solid lines, vertex i = (v[i], m[i])) bounds the P_stick = 0.5 island
      and equals exp18_polygon_v/_m of configs/guettler2010.yaml. Its masses
      reach 8e-10 g and 1.6e-4 g, slightly outside the box.
    polygon:
      v: [100.0, 70.0, 800.0, 200.0, 200.0, 17.0]
      m: [1.6e-4, 5.0e-7, 1.0e-7, 8.0e-10, 1.0e-8, 1.0e-8]

  - id: 19
    panels: [cp, pc]
    rows:
      - {m_min: 1.5e-3, m_max: 3.2e-3, v_min: 200.0, v_max: 700.0, outcomes: [S4, F3]}
    microgravity: true
    reference: 'Sect. \ref{sec:new_exp_3}'
    line: dashed
    note: >-
      New experiment (Sect. 2.2.3): free-falling 1 mm glass bead vs porous
      aggregate. Sect. 2.2.3 gives the aggregate mass as 1.5 to 8.5 mg;
      Table 1 (kept) gives 1.5e-3 -- 3.2e-3 g.
