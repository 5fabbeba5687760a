# The detailed 5 Hz cases at the coarser steps the reproduction already uses at 0.5 Hz (passenger 5e-5 s, freight
# 2e-5 s), five cycles, from the shipped and two other initial slack positions: compared with the rows of
# the C++ items' convergence_5hz rows in docs/history/validation.md, "A coarser 5 Hz step" (superseded by the compiled contacts' steps).
# Cost: 6 detailed runs of 1 s simulated; on 2 idle cores about 40 s.
# Pinned to the C++ feature realization at the steps its numbers were published at (the default is the
# compiled realization since 2026-12-22): the rows in docs/ that cite this study are of that realization.
name: step_5hz_coarse
description: detailed models at 5 Hz, five cycles, at the coarser steps; initial slack position 0.3 / 0.5 / 0.7
base: passenger_detailed          # each case names its own base
overrides:
  excitation.frequency_hz: 5.0
  excitation.cycles: 5
  # the Newton settings of the detailed cases until 2026-12-22 (tolerance 1e-6, 8 iterations per Jacobian), which
  # the rows published from this study used (the detailed cases' defaults are now 1e-5 and 2: study newton_ensemble)
  solver.newton_relative_tolerance: 1.0e-6
  solver.modified_newton_iterations: 8
cases:
  - {name: passenger_5e-5, base: passenger_detailed, solver.step_s: 5.0e-5, contacts.realization: feature}
  - {name: passenger_5e-5_slack_0.3, base: passenger_detailed, solver.step_s: 5.0e-5, initial.slack_position: 0.3, contacts.realization: feature}
  - {name: passenger_5e-5_slack_0.7, base: passenger_detailed, solver.step_s: 5.0e-5, initial.slack_position: 0.7, contacts.realization: feature}
  - {name: freight_2e-5, base: freight_detailed, solver.step_s: 2.0e-5, contacts.realization: feature}
  - {name: freight_2e-5_slack_0.3, base: freight_detailed, solver.step_s: 2.0e-5, initial.slack_position: 0.3, contacts.realization: feature}
  - {name: freight_2e-5_slack_0.7, base: freight_detailed, solver.step_s: 2.0e-5, initial.slack_position: 0.7, contacts.realization: feature}
