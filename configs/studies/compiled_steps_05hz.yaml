# Steps for the compiled contact realization at 0.5 Hz, five cycles (docs/compiled_contact.md, "Convergence"):
# halving pairs passenger 1e-4 / 5e-5 / 2.5e-5 s and freight 1e-4 / 5e-5 / 2.5e-5 s (1e-4 s is the coarsest step the
# 1e-4 s output period allows).
# Cost: 6 detailed runs of 10 s simulated.
name: compiled_steps_05hz
description: compiled realization, detailed models at 0.5 Hz, five cycles, step halving
base: passenger_detailed
overrides:
  excitation.frequency_hz: 0.5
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
  - {name: freight_step_2.5e-5, base: freight_detailed, solver.step_s: 2.5e-5}
  - {name: freight_step_5e-5, base: freight_detailed, solver.step_s: 5.0e-5}
  - {name: freight_step_1e-4, base: freight_detailed, solver.step_s: 1.0e-4}
