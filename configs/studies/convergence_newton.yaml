# The Newton tolerance of the implicit solver over all five cycles at 5 Hz: Exudyn's relative tolerance
# is the factor by which Newton must reduce a step's residual. The shipped 1e-6 against Exudyn's default 1e-8 and a
# looser 1e-4, which needs fewer iterations per step (docs/benchmarks.md). The detailed cases are the ones whose
# contacts switch within steps; the conventional ones carry the dead zone and the friction wedge's sticking.
# Cost: 12 runs of 1 s simulated; on 2 idle cores about 45 s (2026-12-15).
# Pinned to the C++ feature realization at the steps its numbers were published at (the default is the
# compiled realization since 2026-12-22): the rows in docs/ that cite this study are of that realization.
name: convergence_newton
description: Newton relative tolerance 1e-8 / 1e-6 (shipped) / 1e-4, all four 5 Hz cases, five cycles
base: passenger_detailed          # each case names its own base
overrides:
  excitation.frequency_hz: 5.0
  excitation.cycles: 5
  # the Newton settings of the detailed cases until 2026-12-22 (tolerance 1e-6, 8 iterations per Jacobian), which
  # the rows published from this study used (the detailed cases' defaults are now 1e-5 and 2: study newton_ensemble)
  solver.newton_relative_tolerance: 1.0e-6
  solver.modified_newton_iterations: 8
cases:
  - {name: passenger_detailed_tol_1e-8, base: passenger_detailed, solver.newton_relative_tolerance: 1.0e-8, contacts.realization: feature, solver.step_s: 2.0e-5}
  - {name: passenger_detailed_tol_1e-6, base: passenger_detailed, solver.newton_relative_tolerance: 1.0e-6, contacts.realization: feature, solver.step_s: 2.0e-5}
  - {name: passenger_detailed_tol_1e-4, base: passenger_detailed, solver.newton_relative_tolerance: 1.0e-4, contacts.realization: feature, solver.step_s: 2.0e-5}
  - {name: freight_detailed_tol_1e-8, base: freight_detailed, solver.newton_relative_tolerance: 1.0e-8, contacts.realization: feature, solver.step_s: 1.0e-5}
  - {name: freight_detailed_tol_1e-6, base: freight_detailed, solver.newton_relative_tolerance: 1.0e-6, contacts.realization: feature, solver.step_s: 1.0e-5}
  - {name: freight_detailed_tol_1e-4, base: freight_detailed, solver.newton_relative_tolerance: 1.0e-4, contacts.realization: feature, solver.step_s: 1.0e-5}
  - {name: passenger_conventional_tol_1e-8, base: passenger_conventional, solver.newton_relative_tolerance: 1.0e-8}
  - {name: passenger_conventional_tol_1e-6, base: passenger_conventional, solver.newton_relative_tolerance: 1.0e-6}
  - {name: passenger_conventional_tol_1e-4, base: passenger_conventional, solver.newton_relative_tolerance: 1.0e-4}
  - {name: freight_conventional_tol_1e-8, base: freight_conventional, solver.newton_relative_tolerance: 1.0e-8}
  - {name: freight_conventional_tol_1e-6, base: freight_conventional, solver.newton_relative_tolerance: 1.0e-6}
  - {name: freight_conventional_tol_1e-4, base: freight_conventional, solver.newton_relative_tolerance: 1.0e-4}
