# Convergence of the detailed 5 Hz cases over all five cycles: step halving, the initial
# slack position, and the sampling (every run's summary carries metrics_1ms with its range over the
# sampling phases, beside the step-resolved peaks). The nominal runs (the compiled contacts at the shipped
# step, slack position 0.5) are the reproduction's passenger_detailed_f5 and freight_detailed_f5; they are
# repeated here so that the study table holds the whole comparison, with the C++ feature items (the
# reference realization) at their own converged step beside them.
# The conventional models: step halving, and the freight one against its former step and realization (1e-5 s,
# return mapping inside Newton) for the claim that the active set at the shipped step keeps its peaks.
# Cost: 10 detailed runs of 1 s simulated; the two feature runs take most of it (about 5 minutes on 2 idle
# cores); the conventional runs about 15 s.
name: convergence_5hz
description: detailed models at 5 Hz, five cycles; step halving and initial slack position; conventional step halving
base: passenger_detailed          # each case names its own base
overrides:
  excitation.frequency_hz: 5.0
  excitation.cycles: 5
cases:
  - {name: passenger_nominal, base: passenger_detailed}
  - {name: passenger_half_step, base: passenger_detailed, solver.step_s: 5.0e-5}
  - {name: passenger_slack_0.3, base: passenger_detailed, initial.slack_position: 0.3}
  - {name: passenger_slack_0.7, base: passenger_detailed, initial.slack_position: 0.7}
  - {name: freight_nominal, base: freight_detailed}
  - {name: freight_half_step, base: freight_detailed, solver.step_s: 1.25e-5}
  - {name: freight_slack_0.3, base: freight_detailed, initial.slack_position: 0.3}
  - {name: freight_slack_0.7, base: freight_detailed, initial.slack_position: 0.7}
  - {name: passenger_feature_reference, base: passenger_detailed, contacts.realization: feature, solver.step_s: 2.0e-5, solver.newton_relative_tolerance: 1.0e-6, solver.modified_newton_iterations: 8}
  - {name: freight_feature_reference, base: freight_detailed, contacts.realization: feature, solver.step_s: 1.0e-5, solver.newton_relative_tolerance: 1.0e-6, solver.modified_newton_iterations: 8}
  - {name: passenger_conventional_nominal, base: passenger_conventional}
  - {name: passenger_conventional_half_step, base: passenger_conventional, solver.step_s: 5.0e-5}
  - {name: freight_conventional_nominal, base: freight_conventional}
  - {name: freight_conventional_half_step, base: freight_conventional, solver.step_s: 2.5e-5}
  - {name: freight_conventional_former, base: freight_conventional, solver.step_s: 1.0e-5,
     solver.stateful_gears: return_mapping}
