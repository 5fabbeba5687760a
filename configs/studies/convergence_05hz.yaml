# The solver step of the detailed 0.5 Hz cases over all five cycles (issue 10): the reproduction runs them at
# 2.5 (passenger) and 2 (freight) times the coupling's shipped step (exudyn_coupler.reproduce.STEP_S); this study
# repeats them at the shipped step, so that the table holds the comparison of the step-resolved and the 1 ms
# statistics. (4e-5 s for the passenger does not divide the 1e-4 s output period: its samples are irregular.)
# Cost: 4 detailed runs of 10 s simulated; on 2 idle cores about 4 minutes.
name: convergence_05hz
description: detailed models at 0.5 Hz, five cycles; the reproduction's coarser step against the shipped step
base: passenger_detailed          # each case names its own base
overrides:
  excitation.frequency_hz: 0.5
  excitation.cycles: 5
cases:
  - {name: passenger_step_2e-5, base: passenger_detailed, solver.step_s: 2.0e-5}
  - {name: passenger_step_5e-5, base: passenger_detailed, solver.step_s: 5.0e-5}
  - {name: freight_step_1e-5, base: freight_detailed, solver.step_s: 1.0e-5}
  - {name: freight_step_2e-5, base: freight_detailed, solver.step_s: 2.0e-5}
