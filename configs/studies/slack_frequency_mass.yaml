# The three-way study of contour slack 0-20 mm x frequency 0.5-5 Hz x coupler mass 50-150 %
# (freight, detailed model, 2 cycles).  60 cases, 110 s simulated in all, ~3 h of CPU at 60-180 s
# wall per simulated second: about 25 min on 8 workers.  Run it on a cluster, e.g.
#   exudyn-coupler study slack_frequency_mass --out /shared/sfm --scheduler tcp://scheduler:8786
name: slack_frequency_mass
description: freight detailed model; contour slack x excitation frequency x coupler mass
base: freight_detailed
overrides:
  excitation.cycles: 2
  # the Newton settings of the detailed cases until 2026-12-22 (tolerance 1e-6, 8 iterations per Jacobian), which
  # the rows published from this study used (the detailed cases' defaults are now 1e-5 and 2: study newton_ensemble)
  solver.newton_relative_tolerance: 1.0e-6
  solver.modified_newton_iterations: 8
zip:
  slacks.d_lc_m: [0.0, 5.0e-3, 10.0e-3, 15.0e-3, 20.0e-3]
  slacks.d_rc_m: [0.0, 5.0e-3, 10.0e-3, 15.0e-3, 20.0e-3]
grid:
  excitation.frequency_hz: [0.5, 1.0, 2.0, 5.0]
  bodies.coupler.mass_kg: {scale: [0.5, 1.0, 1.5]}
