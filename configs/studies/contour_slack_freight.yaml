# Contour slack of the freight (E-type) coupling vs peak contact force and draft gear reaction.
# The contour slacks d_lc and d_rc (paper 3.2.5: 12 mm each) are varied together from 0 to 20 mm;
# the knuckle slacks stay at 1.5 mm, so the free play d_lk + d_rk + min(d_lc, d_rc) goes 3-23 mm.
# Used by notebooks/contour_slack_freight.ipynb (which shortens the run in quick mode).
# Cost: 9 detailed runs of 0.4 s simulated time (2 cycles), 2-3 min wall each (~12 min on 2 workers).
name: contour_slack_freight
description: freight coupling, detailed model, 400 kN at 5 Hz; contour slack 0-20 mm
base: freight_detailed
overrides:
  excitation.frequency_hz: 5.0
  excitation.cycles: 2
  # above 15 mm of contour slack single impacts reach 4-5 MN, which the linear 2e9 N/m face law turns
  # into 2-2.5 mm of penetration; the 4 mm spheres still hold there, so the guard is raised from 2 mm
  contacts.penetration_limit_m: 3.0e-3
  # the Newton settings of the detailed cases until 2026-12-22 (tolerance 1e-6, 8 iterations per Jacobian), which
  # the rows published from this study used (the detailed cases' defaults are now 1e-5 and 2: study newton_ensemble)
  solver.newton_relative_tolerance: 1.0e-6
  solver.modified_newton_iterations: 8
zip:
  slacks.d_lc_m: [0.0, 2.5e-3, 5.0e-3, 7.5e-3, 10.0e-3, 12.5e-3, 15.0e-3, 17.5e-3, 20.0e-3]
  slacks.d_rc_m: [0.0, 2.5e-3, 5.0e-3, 7.5e-3, 10.0e-3, 12.5e-3, 15.0e-3, 17.5e-3, 20.0e-3]
