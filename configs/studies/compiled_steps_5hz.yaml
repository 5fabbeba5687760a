# Coarser steps for the compiled contact realization at 5 Hz, five cycles (docs/compiled_contact.md, "Convergence"):
# with compiled_equivalence_5hz (the shipped steps and their halves) every step here has its half in one of the
# two studies: passenger 1e-4 / 5e-5 / 2.5e-5 s, freight 5e-5 / 2.5e-5 and 2e-5 / 1e-5 s.
# Cost: 6 detailed runs of 1 s simulated.
name: compiled_steps_5hz
description: compiled realization, detailed models at 5 Hz, five cycles, coarser steps
base: passenger_detailed
overrides:
  excitation.frequency_hz: 5.0
  excitation.cycles: 5
  contacts.realization: compiled
  # the Newton settings of the detailed cases until 2026-12-22 (tolerance 1e-6, 8 iterations per Jacobian), which
  # the rows published from this study used (the detailed cases' defaults are now 1e-5 and 2: study newton_ensemble)
  solver.newton_relative_tolerance: 1.0e-6
  solver.modified_newton_iterations: 8
cases:
  - {name: passenger_step_2.5e-5, base: passenger_detailed, solver.step_s: 2.5e-5}
  - {name: passenger_step_5e-5, base: passenger_detailed, solver.step_s: 5.0e-5}
  - {name: passenger_step_1e-4, base: passenger_detailed, solver.step_s: 1.0e-4}
  - {name: freight_step_2e-5, base: freight_detailed, solver.step_s: 2.0e-5}
  - {name: freight_step_2.5e-5, base: freight_detailed, solver.step_s: 2.5e-5}
  - {name: freight_step_5e-5, base: freight_detailed, solver.step_s: 5.0e-5}
