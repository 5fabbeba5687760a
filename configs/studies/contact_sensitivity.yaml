# Sensitivity of the detailed 5 Hz cases to the contact parameters (issues 10 and 11), over all five cycles
# (the later cycles hold the freight rattling bursts). Default realization: feature, linear law at the
# paper's damping (restitution about 0.99 for the knuckle on its coupler). Variations:
# - dissipation as a coefficient of restitution: the `restitution` law (every impact faster than 0.5 m/s
#   rebounds at c_r; docs/contact_laws.md) at c_r = 0.9, 0.7, 0.5, with the paper's linear stiffness;
# - the force exponent: the same law with Hertz's n = 1.5 (k is then the secant stiffness at 1 mm);
# - the stiffness per contact pair: half and twice the paper's 2e9 N/m; and general_contact's sharing
#   (every drawn face the full stiffness, contacts.feature.stiffness_per: face);
# - the friction coefficient 0.2 and 0.4 around the 0.3 assumed (steel on steel, [63, 64]);
# - the reference realization general_contact at the same law.
# Not computable by either realization, so not in the table: the impact law's d_max and static/dynamic
# friction (docs/contact_laws.md).
# Cost: 22 detailed runs of 1 s simulated, about 8 minutes on 2 idle cores (the general_contact pair 3).
# Pinned to the C++ feature realization at the steps its numbers were published at (the default is the
# compiled realization since 2026-12-22): the rows in docs/ that cite this study are of that realization.
name: contact_sensitivity
description: detailed models at 5 Hz, five cycles; restitution, exponent, stiffness per pair, friction, realization
base: passenger_detailed
overrides:
  excitation.frequency_hz: 5.0
  excitation.cycles: 5
  # the Newton settings of the detailed cases until 2026-12-22 (tolerance 1e-6, 8 iterations per Jacobian), which
  # the rows published from this study used (the detailed cases' defaults are now 1e-5 and 2: study newton_ensemble)
  solver.newton_relative_tolerance: 1.0e-6
  solver.modified_newton_iterations: 8
cases:
  - {name: passenger_paper_damping, base: passenger_detailed, contacts.realization: feature, solver.step_s: 2.0e-5}
  - {name: passenger_cr0.9, base: passenger_detailed, contacts.law: restitution, contacts.laws.restitution.restitution_coefficient: 0.9, contacts.realization: feature, solver.step_s: 2.0e-5}
  - {name: passenger_cr0.7, base: passenger_detailed, contacts.law: restitution, contacts.laws.restitution.restitution_coefficient: 0.7, contacts.realization: feature, solver.step_s: 2.0e-5}
  - {name: passenger_cr0.5, base: passenger_detailed, contacts.law: restitution, contacts.laws.restitution.restitution_coefficient: 0.5, contacts.realization: feature, solver.step_s: 2.0e-5}
  - {name: passenger_cr0.7_n1.5, base: passenger_detailed, contacts.law: restitution, contacts.laws.restitution.restitution_coefficient: 0.7, contacts.laws.restitution.exponent: 1.5, contacts.realization: feature, solver.step_s: 2.0e-5}
  - {name: passenger_k1e9, base: passenger_detailed, contacts.laws.linear.stiffness_N_per_m: 1.0e+9, contacts.realization: feature, solver.step_s: 2.0e-5}
  - {name: passenger_k4e9, base: passenger_detailed, contacts.laws.linear.stiffness_N_per_m: 4.0e+9, contacts.realization: feature, solver.step_s: 2.0e-5}
  - {name: passenger_k_per_face, base: passenger_detailed, contacts.feature.stiffness_per: face, contacts.realization: feature, solver.step_s: 2.0e-5}
  - {name: passenger_mu0.2, base: passenger_detailed, contacts.friction.parameters.mu_d: 0.2, contacts.realization: feature, solver.step_s: 2.0e-5}
  - {name: passenger_mu0.4, base: passenger_detailed, contacts.friction.parameters.mu_d: 0.4, contacts.realization: feature, solver.step_s: 2.0e-5}
  - {name: passenger_general_contact, base: passenger_detailed, contacts.realization: general_contact, solver.step_s: 2.0e-5}
  - {name: freight_paper_damping, base: freight_detailed, contacts.realization: feature, solver.step_s: 1.0e-5}
  - {name: freight_cr0.9, base: freight_detailed, contacts.law: restitution, contacts.laws.restitution.restitution_coefficient: 0.9, contacts.realization: feature, solver.step_s: 1.0e-5}
  - {name: freight_cr0.7, base: freight_detailed, contacts.law: restitution, contacts.laws.restitution.restitution_coefficient: 0.7, contacts.realization: feature, solver.step_s: 1.0e-5}
  - {name: freight_cr0.5, base: freight_detailed, contacts.law: restitution, contacts.laws.restitution.restitution_coefficient: 0.5, contacts.realization: feature, solver.step_s: 1.0e-5}
  - {name: freight_cr0.7_n1.5, base: freight_detailed, contacts.law: restitution, contacts.laws.restitution.restitution_coefficient: 0.7, contacts.laws.restitution.exponent: 1.5, contacts.realization: feature, solver.step_s: 1.0e-5}
  - {name: freight_k1e9, base: freight_detailed, contacts.laws.linear.stiffness_N_per_m: 1.0e+9, contacts.realization: feature, solver.step_s: 1.0e-5}
  - {name: freight_k4e9, base: freight_detailed, contacts.laws.linear.stiffness_N_per_m: 4.0e+9, contacts.realization: feature, solver.step_s: 1.0e-5}
  - {name: freight_k_per_face, base: freight_detailed, contacts.feature.stiffness_per: face, contacts.realization: feature, solver.step_s: 1.0e-5}
  - {name: freight_mu0.2, base: freight_detailed, contacts.friction.parameters.mu_d: 0.2, contacts.realization: feature, solver.step_s: 1.0e-5}
  - {name: freight_mu0.4, base: freight_detailed, contacts.friction.parameters.mu_d: 0.4, contacts.realization: feature, solver.step_s: 1.0e-5}
  - {name: freight_general_contact, base: freight_detailed, contacts.realization: general_contact, solver.step_s: 1.0e-5}
