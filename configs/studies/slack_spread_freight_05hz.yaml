# How reproducible is the freight 0.5 Hz contact peak? One cycle of the detailed freight case, the
# initial slack position moved in steps of 0.025 over 0.4-0.6 (+-1.5 mm of the 15 mm free play), in both
# contact realizations at the paper's damping. The peak is the largest impact of a rattling burst
# (restitution about 0.99); its spread, and the two realizations' ensembles of nine starts each, are the
# yardstick for the feature/general_contact equivalence (docs/feature_contact.md).
# Cost: 18 runs of 2 s simulated, about 10 minutes on 2 idle cores (general_contact about 80 s a run).
# Pinned to the C++ feature realization at the steps its numbers were published at (the default is the
# compiled realization since 2026-12-22): the rows in docs/ that cite this study are of that realization.
name: slack_spread_freight_05hz
description: freight detailed 0.5 Hz, one cycle; initial slack position 0.4-0.6 in steps of 0.025, both realizations
base: freight_detailed
overrides:
  excitation.frequency_hz: 0.5
  excitation.cycles: 1
  # the Newton settings of the detailed cases until 2026-12-22 (tolerance 1e-6, 8 iterations per Jacobian), which
  # the rows published from this study used (the detailed cases' defaults are now 1e-5 and 2: study newton_ensemble)
  solver.newton_relative_tolerance: 1.0e-6
  solver.modified_newton_iterations: 8
cases:
  - {name: gc_slack_0.4, contacts.realization: general_contact, initial.slack_position: 0.4, solver.step_s: 1.0e-5}
  - {name: gc_slack_0.425, contacts.realization: general_contact, initial.slack_position: 0.425, solver.step_s: 1.0e-5}
  - {name: gc_slack_0.45, contacts.realization: general_contact, initial.slack_position: 0.45, solver.step_s: 1.0e-5}
  - {name: gc_slack_0.475, contacts.realization: general_contact, initial.slack_position: 0.475, solver.step_s: 1.0e-5}
  - {name: gc_slack_0.5, contacts.realization: general_contact, solver.step_s: 1.0e-5}
  - {name: gc_slack_0.525, contacts.realization: general_contact, initial.slack_position: 0.525, solver.step_s: 1.0e-5}
  - {name: gc_slack_0.55, contacts.realization: general_contact, initial.slack_position: 0.55, solver.step_s: 1.0e-5}
  - {name: gc_slack_0.575, contacts.realization: general_contact, initial.slack_position: 0.575, solver.step_s: 1.0e-5}
  - {name: gc_slack_0.6, contacts.realization: general_contact, initial.slack_position: 0.6, solver.step_s: 1.0e-5}
  - {name: feature_face_slack_0.4, contacts.feature.stiffness_per: face, initial.slack_position: 0.4, contacts.realization: feature, solver.step_s: 1.0e-5}
  - {name: feature_face_slack_0.425, contacts.feature.stiffness_per: face, initial.slack_position: 0.425, contacts.realization: feature, solver.step_s: 1.0e-5}
  - {name: feature_face_slack_0.45, contacts.feature.stiffness_per: face, initial.slack_position: 0.45, contacts.realization: feature, solver.step_s: 1.0e-5}
  - {name: feature_face_slack_0.475, contacts.feature.stiffness_per: face, initial.slack_position: 0.475, contacts.realization: feature, solver.step_s: 1.0e-5}
  - {name: feature_face_slack_0.5, contacts.feature.stiffness_per: face, contacts.realization: feature, solver.step_s: 1.0e-5}
  - {name: feature_face_slack_0.525, contacts.feature.stiffness_per: face, initial.slack_position: 0.525, contacts.realization: feature, solver.step_s: 1.0e-5}
  - {name: feature_face_slack_0.55, contacts.feature.stiffness_per: face, initial.slack_position: 0.55, contacts.realization: feature, solver.step_s: 1.0e-5}
  - {name: feature_face_slack_0.575, contacts.feature.stiffness_per: face, initial.slack_position: 0.575, contacts.realization: feature, solver.step_s: 1.0e-5}
  - {name: feature_face_slack_0.6, contacts.feature.stiffness_per: face, initial.slack_position: 0.6, contacts.realization: feature, solver.step_s: 1.0e-5}
