# The solver step of the detailed 0.5 Hz cases over all five cycles: the compiled contacts at the shipped step
# (the reproduction's) and at half of it, so that the table holds the comparison of the step-resolved and the
# 1 ms statistics, and the C++ feature items (the reference realization) at the step they were published at.
# The conventional models likewise: the reproduction's freight step (1e-4 s) against the shipped one (5e-5 s)
# and the former 1e-5 s with the return mapping inside Newton; the passenger at its shipped 1e-4 s and halved.
# Cost: 6 detailed runs of 10 s simulated; the two feature runs take most of it (about 5 minutes on 2 idle
# cores); the conventional runs about a minute, most of it the former freight step.
name: convergence_05hz
description: detailed and conventional models at 0.5 Hz, five cycles; the reproduction's coarser step against the shipped step
base: passenger_detailed          # each case names its own base
overrides:
  excitation.frequency_hz: 0.5
  excitation.cycles: 5
cases:
  - {name: passenger_step_1e-4, base: passenger_detailed}
  - {name: passenger_step_5e-5, base: passenger_detailed, solver.step_s: 5.0e-5}
  - {name: freight_step_5e-5, base: freight_detailed, solver.step_s: 5.0e-5}
  - {name: freight_step_2.5e-5, base: freight_detailed, solver.step_s: 2.5e-5}
  - {name: passenger_feature_reference, base: passenger_detailed, contacts.realization: feature, solver.step_s: 5.0e-5, solver.newton_relative_tolerance: 1.0e-6, solver.modified_newton_iterations: 8}
  - {name: freight_feature_reference, base: freight_detailed, contacts.realization: feature, solver.step_s: 2.0e-5, solver.newton_relative_tolerance: 1.0e-6, solver.modified_newton_iterations: 8}
  - {name: passenger_conventional_step_1e-4, base: passenger_conventional}
  - {name: passenger_conventional_step_5e-5, base: passenger_conventional, solver.step_s: 5.0e-5}
  - {name: freight_conventional_step_1e-4, base: freight_conventional, solver.step_s: 1.0e-4}
  - {name: freight_conventional_step_5e-5, base: freight_conventional}
  - {name: freight_conventional_former, base: freight_conventional, solver.step_s: 1.0e-5,
     solver.stateful_gears: return_mapping}
