# Modified Newton's iterations on one Jacobian before Exudyn updates it (solver.modified_newton_iterations;
# Exudyn's maxModifiedNewtonIterations, default 8): the paper's eight cases at the reproduction's steps
# (paper.reproduce.STEP_S), five cycles, with 8 (Exudyn's default, shipped), 3 and 2 iterations at the shipped
# tolerance 1e-6, and 8 and 2 at 1e-8 as the reference for what the tolerance leaves open.  Where the contact and
# gear Jacobians are cheap (the compiled contacts), fewer iterations per Jacobian cost less per step
# (docs/benchmarks.md, "Newton's modified iterations"); the study shows what they change (docs/validation.md,
# "Modified Newton's iterations").  Cost: 40 runs, 119 s on 2 idle cores (2026-12-22).
name: newton_iterations
description: modified Newton iterations per Jacobian 8 (shipped) / 3 / 2 at tolerance 1e-6, and 8 / 2 at 1e-8, the paper's eight cases, five cycles
base: passenger_detailed          # each case names its own base
overrides:
  excitation.cycles: 5
  # the Newton settings of the detailed cases until 2026-12-22 (tolerance 1e-6, 8 iterations per Jacobian), which
  # the rows published from this study used (the detailed cases' defaults are now 1e-5 and 2: study newton_ensemble)
  solver.newton_relative_tolerance: 1.0e-6
  solver.modified_newton_iterations: 8
cases:
  - {name: passenger_detailed_5hz_it8, base: passenger_detailed, excitation.frequency_hz: 5.0, solver.modified_newton_iterations: 8}
  - {name: passenger_detailed_5hz_it2, base: passenger_detailed, excitation.frequency_hz: 5.0, solver.modified_newton_iterations: 2}
  - {name: passenger_detailed_5hz_it3, base: passenger_detailed, excitation.frequency_hz: 5.0, solver.modified_newton_iterations: 3}
  - {name: passenger_detailed_5hz_it8_tol_1e-8, base: passenger_detailed, excitation.frequency_hz: 5.0, solver.modified_newton_iterations: 8, solver.newton_relative_tolerance: 1.0e-08}
  - {name: passenger_detailed_5hz_it2_tol_1e-8, base: passenger_detailed, excitation.frequency_hz: 5.0, solver.modified_newton_iterations: 2, solver.newton_relative_tolerance: 1.0e-08}
  - {name: passenger_detailed_05hz_it8, base: passenger_detailed, excitation.frequency_hz: 0.5, solver.modified_newton_iterations: 8}
  - {name: passenger_detailed_05hz_it2, base: passenger_detailed, excitation.frequency_hz: 0.5, solver.modified_newton_iterations: 2}
  - {name: passenger_detailed_05hz_it3, base: passenger_detailed, excitation.frequency_hz: 0.5, solver.modified_newton_iterations: 3}
  - {name: passenger_detailed_05hz_it8_tol_1e-8, base: passenger_detailed, excitation.frequency_hz: 0.5, solver.modified_newton_iterations: 8, solver.newton_relative_tolerance: 1.0e-08}
  - {name: passenger_detailed_05hz_it2_tol_1e-8, base: passenger_detailed, excitation.frequency_hz: 0.5, solver.modified_newton_iterations: 2, solver.newton_relative_tolerance: 1.0e-08}
  - {name: freight_detailed_5hz_it8, base: freight_detailed, excitation.frequency_hz: 5.0, solver.modified_newton_iterations: 8}
  - {name: freight_detailed_5hz_it2, base: freight_detailed, excitation.frequency_hz: 5.0, solver.modified_newton_iterations: 2}
  - {name: freight_detailed_5hz_it3, base: freight_detailed, excitation.frequency_hz: 5.0, solver.modified_newton_iterations: 3}
  - {name: freight_detailed_5hz_it8_tol_1e-8, base: freight_detailed, excitation.frequency_hz: 5.0, solver.modified_newton_iterations: 8, solver.newton_relative_tolerance: 1.0e-08}
  - {name: freight_detailed_5hz_it2_tol_1e-8, base: freight_detailed, excitation.frequency_hz: 5.0, solver.modified_newton_iterations: 2, solver.newton_relative_tolerance: 1.0e-08}
  - {name: freight_detailed_05hz_it8, base: freight_detailed, excitation.frequency_hz: 0.5, solver.modified_newton_iterations: 8, solver.step_s: 5.0e-05}
  - {name: freight_detailed_05hz_it2, base: freight_detailed, excitation.frequency_hz: 0.5, solver.modified_newton_iterations: 2, solver.step_s: 5.0e-05}
  - {name: freight_detailed_05hz_it3, base: freight_detailed, excitation.frequency_hz: 0.5, solver.modified_newton_iterations: 3, solver.step_s: 5.0e-05}
  - {name: freight_detailed_05hz_it8_tol_1e-8, base: freight_detailed, excitation.frequency_hz: 0.5, solver.modified_newton_iterations: 8, solver.newton_relative_tolerance: 1.0e-08, solver.step_s: 5.0e-05}
  - {name: freight_detailed_05hz_it2_tol_1e-8, base: freight_detailed, excitation.frequency_hz: 0.5, solver.modified_newton_iterations: 2, solver.newton_relative_tolerance: 1.0e-08, solver.step_s: 5.0e-05}
  - {name: passenger_conventional_5hz_it8, base: passenger_conventional, excitation.frequency_hz: 5.0, solver.modified_newton_iterations: 8}
  - {name: passenger_conventional_5hz_it2, base: passenger_conventional, excitation.frequency_hz: 5.0, solver.modified_newton_iterations: 2}
  - {name: passenger_conventional_5hz_it3, base: passenger_conventional, excitation.frequency_hz: 5.0, solver.modified_newton_iterations: 3}
  - {name: passenger_conventional_5hz_it8_tol_1e-8, base: passenger_conventional, excitation.frequency_hz: 5.0, solver.modified_newton_iterations: 8, solver.newton_relative_tolerance: 1.0e-08}
  - {name: passenger_conventional_5hz_it2_tol_1e-8, base: passenger_conventional, excitation.frequency_hz: 5.0, solver.modified_newton_iterations: 2, solver.newton_relative_tolerance: 1.0e-08}
  - {name: passenger_conventional_05hz_it8, base: passenger_conventional, excitation.frequency_hz: 0.5, solver.modified_newton_iterations: 8}
  - {name: passenger_conventional_05hz_it2, base: passenger_conventional, excitation.frequency_hz: 0.5, solver.modified_newton_iterations: 2}
  - {name: passenger_conventional_05hz_it3, base: passenger_conventional, excitation.frequency_hz: 0.5, solver.modified_newton_iterations: 3}
  - {name: passenger_conventional_05hz_it8_tol_1e-8, base: passenger_conventional, excitation.frequency_hz: 0.5, solver.modified_newton_iterations: 8, solver.newton_relative_tolerance: 1.0e-08}
  - {name: passenger_conventional_05hz_it2_tol_1e-8, base: passenger_conventional, excitation.frequency_hz: 0.5, solver.modified_newton_iterations: 2, solver.newton_relative_tolerance: 1.0e-08}
  - {name: freight_conventional_5hz_it8, base: freight_conventional, excitation.frequency_hz: 5.0, solver.modified_newton_iterations: 8}
  - {name: freight_conventional_5hz_it2, base: freight_conventional, excitation.frequency_hz: 5.0, solver.modified_newton_iterations: 2}
  - {name: freight_conventional_5hz_it3, base: freight_conventional, excitation.frequency_hz: 5.0, solver.modified_newton_iterations: 3}
  - {name: freight_conventional_5hz_it8_tol_1e-8, base: freight_conventional, excitation.frequency_hz: 5.0, solver.modified_newton_iterations: 8, solver.newton_relative_tolerance: 1.0e-08}
  - {name: freight_conventional_5hz_it2_tol_1e-8, base: freight_conventional, excitation.frequency_hz: 5.0, solver.modified_newton_iterations: 2, solver.newton_relative_tolerance: 1.0e-08}
  - {name: freight_conventional_05hz_it8, base: freight_conventional, excitation.frequency_hz: 0.5, solver.modified_newton_iterations: 8, solver.step_s: 1.0e-04}
  - {name: freight_conventional_05hz_it2, base: freight_conventional, excitation.frequency_hz: 0.5, solver.modified_newton_iterations: 2, solver.step_s: 1.0e-04}
  - {name: freight_conventional_05hz_it3, base: freight_conventional, excitation.frequency_hz: 0.5, solver.modified_newton_iterations: 3, solver.step_s: 1.0e-04}
  - {name: freight_conventional_05hz_it8_tol_1e-8, base: freight_conventional, excitation.frequency_hz: 0.5, solver.modified_newton_iterations: 8, solver.newton_relative_tolerance: 1.0e-08, solver.step_s: 1.0e-04}
  - {name: freight_conventional_05hz_it2_tol_1e-8, base: freight_conventional, excitation.frequency_hz: 0.5, solver.modified_newton_iterations: 2, solver.newton_relative_tolerance: 1.0e-08, solver.step_s: 1.0e-04}
