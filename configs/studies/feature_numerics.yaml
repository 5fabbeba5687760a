# The feature realization's own numerical choices: where its contact points sit and how deep they
# act, varied around the shipped values on both detailed 5 Hz cases over all five cycles, as the step and
# the tolerance are in docs/validation.md. None of them is physics: the paper's contact is a stiffness per
# pair, and these place the points that carry it.
#   engagement_depth_m (5 mm): the sphere radius; the penetration guard is 0.8 of it
#   end_inset_m (2 mm): the points' distance from the ends of the overlap of two facing faces (the contact's
#     moment arm); above the 0.75 mm lateral knuckle play
#   capture_m (30 mm): the largest initial gap of two faces that get points; above the 15 mm freight free
#     play, below the 40 mm spacing of the knuckle cavity walls
# The nominal runs are those of convergence_5hz (repeated so that the table holds the comparison).
# Cost: 14 runs of 1 s simulated, 97 s on 2 idle cores (2026-12-15).
# Pinned to the C++ feature realization at the steps its numbers were published at (the default is the
# compiled realization since 2026-12-22): the rows in docs/ that cite this study are of that realization.
name: feature_numerics
description: detailed models at 5 Hz, five cycles; the feature realization's point placement and engagement depth
base: passenger_detailed
overrides:
  excitation.frequency_hz: 5.0
  excitation.cycles: 5
  # the Newton settings of the detailed cases until 2026-12-22 (tolerance 1e-6, 8 iterations per Jacobian), which
  # the rows published from this study used (the detailed cases' defaults are now 1e-5 and 2: study newton_ensemble)
  solver.newton_relative_tolerance: 1.0e-6
  solver.modified_newton_iterations: 8
cases:
  - {name: passenger_nominal, base: passenger_detailed, contacts.realization: feature, solver.step_s: 2.0e-5}
  - {name: passenger_depth_2.5mm, base: passenger_detailed, contacts.feature.engagement_depth_m: 2.5e-3, contacts.realization: feature, solver.step_s: 2.0e-5}
  - {name: passenger_depth_10mm, base: passenger_detailed, contacts.feature.engagement_depth_m: 1.0e-2, contacts.realization: feature, solver.step_s: 2.0e-5}
  - {name: passenger_inset_1mm, base: passenger_detailed, contacts.feature.end_inset_m: 1.0e-3, contacts.realization: feature, solver.step_s: 2.0e-5}
  - {name: passenger_inset_4mm, base: passenger_detailed, contacts.feature.end_inset_m: 4.0e-3, contacts.realization: feature, solver.step_s: 2.0e-5}
  - {name: passenger_capture_20mm, base: passenger_detailed, contacts.feature.capture_m: 0.02, contacts.realization: feature, solver.step_s: 2.0e-5}
  - {name: passenger_capture_35mm, base: passenger_detailed, contacts.feature.capture_m: 0.035, contacts.realization: feature, solver.step_s: 2.0e-5}
  - {name: freight_nominal, base: freight_detailed, contacts.realization: feature, solver.step_s: 1.0e-5}
  - {name: freight_depth_2.5mm, base: freight_detailed, contacts.feature.engagement_depth_m: 2.5e-3, contacts.realization: feature, solver.step_s: 1.0e-5}
  - {name: freight_depth_10mm, base: freight_detailed, contacts.feature.engagement_depth_m: 1.0e-2, contacts.realization: feature, solver.step_s: 1.0e-5}
  - {name: freight_inset_1mm, base: freight_detailed, contacts.feature.end_inset_m: 1.0e-3, contacts.realization: feature, solver.step_s: 1.0e-5}
  - {name: freight_inset_4mm, base: freight_detailed, contacts.feature.end_inset_m: 4.0e-3, contacts.realization: feature, solver.step_s: 1.0e-5}
  - {name: freight_capture_20mm, base: freight_detailed, contacts.feature.capture_m: 0.02, contacts.realization: feature, solver.step_s: 1.0e-5}
  - {name: freight_capture_35mm, base: freight_detailed, contacts.feature.capture_m: 0.035, contacts.realization: feature, solver.step_s: 1.0e-5}
