# The compiled contact realization against the C++ feature items (issue 23 item 5), five 5 Hz cycles, linear law:
# the same points and law at the couplings' shipped steps, and the compiled realization at half the step, whose
# change is its own step-to-step spread (docs/compiled_contact.md, "Equivalence").
# Cost: 6 detailed runs of 1 s simulated.
name: compiled_equivalence_5hz
description: compiled vs feature, detailed models at 5 Hz, five cycles; the compiled realization's step halved
base: passenger_detailed
overrides:
  excitation.frequency_hz: 5.0
  excitation.cycles: 5
  # the Newton settings of the detailed cases until 2026-12-22 (tolerance 1e-6, 8 iterations per Jacobian), which
  # the rows published from this study used (the detailed cases' defaults are now 1e-5 and 2: study newton_ensemble)
  solver.newton_relative_tolerance: 1.0e-6
  solver.modified_newton_iterations: 8
cases:
  - {name: passenger_feature, base: passenger_detailed, contacts.realization: feature}
  - {name: passenger_compiled, base: passenger_detailed, contacts.realization: compiled}
  - {name: passenger_compiled_half_step, base: passenger_detailed, contacts.realization: compiled, solver.step_s: 1.0e-5}
  - {name: freight_feature, base: freight_detailed, contacts.realization: feature}
  - {name: freight_compiled, base: freight_detailed, contacts.realization: compiled}
  - {name: freight_compiled_half_step, base: freight_detailed, contacts.realization: compiled, solver.step_s: 5.0e-6}
