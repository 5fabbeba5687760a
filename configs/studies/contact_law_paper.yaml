# The paper's contact law (section 3.2.3) against the default one, over all five cycles of the four detailed
# cases: ADAMS's IMPACT force k delta^e with its damping ramped up over d_max, and static and dynamic
# friction with the stiction transition velocity 1e-2 m/s, which only the feature_laws realization computes;
# against the default feature realization with the linear law and Coulomb friction. At 5 Hz the feature_laws
# realization with the linear law is run too (its agreement with feature over the whole run), and the law and the
# friction changed one at a time.
# Parameters: contactlaws defaults (docs/contact_laws.md: e = 2.2, d_max = 0.01 mm, c_max = 2e3 N s/m;
# mu_s = 0.4, mu_d = 0.3, transition velocity 1 m/s, all assumptions in docs/assumptions.md).
# The 0.5 Hz cases at the reproduction's step (exudyn_coupler.reproduce.STEP_S), listed first: they take longest.
# Two more 5 Hz runs take the Hertz exponent 1.5 and d_max = 0.1 mm, the steel-steel values of the SolidWorks
# Motion / Adams material table as copied in secondary sources (ref. [62] of the paper is not identified;
# docs/contact_laws.md).
# Cost: 16 detailed runs; on 2 cores about 16 minutes (the first 14 took 12, the two e = 1.5 runs 4).
# Pinned to the C++ feature realization at the steps its numbers were published at (the default is the
# compiled realization since 2026-12-22): the rows in docs/ that cite this study are of that realization.
name: contact_law_paper
description: detailed models, five cycles; the paper's impact law with static/dynamic friction (feature_laws) against the default
base: passenger_detailed          # each case names its own base
overrides:
  excitation.cycles: 5
  # the Newton settings of the detailed cases until 2026-12-22 (tolerance 1e-6, 8 iterations per Jacobian), which
  # the rows published from this study used (the detailed cases' defaults are now 1e-5 and 2: study newton_ensemble)
  solver.newton_relative_tolerance: 1.0e-6
  solver.modified_newton_iterations: 8
cases:
  - {name: passenger_05hz_laws_impact, base: passenger_detailed, excitation.frequency_hz: 0.5, solver.step_s: 5.0e-5, contacts.realization: feature_laws, contacts.law: impact, contacts.friction.model: static_dynamic}
  - {name: freight_05hz_laws_impact, base: freight_detailed, excitation.frequency_hz: 0.5, solver.step_s: 2.0e-5, contacts.realization: feature_laws, contacts.law: impact, contacts.friction.model: static_dynamic}
  - {name: passenger_05hz_feature_linear, base: passenger_detailed, excitation.frequency_hz: 0.5, solver.step_s: 5.0e-5, contacts.realization: feature}
  - {name: freight_05hz_feature_linear, base: freight_detailed, excitation.frequency_hz: 0.5, solver.step_s: 2.0e-5, contacts.realization: feature}
  - {name: passenger_5hz_laws_impact_coulomb, base: passenger_detailed, excitation.frequency_hz: 5.0, contacts.realization: feature_laws, contacts.law: impact, solver.step_s: 2.0e-5}
  - {name: passenger_5hz_laws_linear_static_dynamic, base: passenger_detailed, excitation.frequency_hz: 5.0, contacts.realization: feature_laws, contacts.friction.model: static_dynamic, solver.step_s: 2.0e-5}
  - {name: freight_5hz_laws_impact_coulomb, base: freight_detailed, excitation.frequency_hz: 5.0, contacts.realization: feature_laws, contacts.law: impact, solver.step_s: 1.0e-5}
  - {name: freight_5hz_laws_linear_static_dynamic, base: freight_detailed, excitation.frequency_hz: 5.0, contacts.realization: feature_laws, contacts.friction.model: static_dynamic, solver.step_s: 1.0e-5}
  - {name: passenger_5hz_feature_linear, base: passenger_detailed, excitation.frequency_hz: 5.0, contacts.realization: feature, solver.step_s: 2.0e-5}
  - {name: passenger_5hz_laws_linear, base: passenger_detailed, excitation.frequency_hz: 5.0, contacts.realization: feature_laws, solver.step_s: 2.0e-5}
  - {name: passenger_5hz_laws_impact, base: passenger_detailed, excitation.frequency_hz: 5.0, contacts.realization: feature_laws, contacts.law: impact, contacts.friction.model: static_dynamic, solver.step_s: 2.0e-5}
  - {name: freight_5hz_feature_linear, base: freight_detailed, excitation.frequency_hz: 5.0, contacts.realization: feature, solver.step_s: 1.0e-5}
  - {name: freight_5hz_laws_linear, base: freight_detailed, excitation.frequency_hz: 5.0, contacts.realization: feature_laws, solver.step_s: 1.0e-5}
  - {name: freight_5hz_laws_impact, base: freight_detailed, excitation.frequency_hz: 5.0, contacts.realization: feature_laws, contacts.law: impact, contacts.friction.model: static_dynamic, solver.step_s: 1.0e-5}
  - {name: passenger_5hz_laws_impact_hertz, base: passenger_detailed, excitation.frequency_hz: 5.0, contacts.realization: feature_laws, contacts.law: impact, contacts.friction.model: static_dynamic, contacts.laws.impact.exponent: 1.5, contacts.laws.impact.damping_depth_m: 1.0e-4, solver.step_s: 2.0e-5}
  - {name: freight_5hz_laws_impact_hertz, base: freight_detailed, excitation.frequency_hz: 5.0, contacts.realization: feature_laws, contacts.law: impact, contacts.friction.model: static_dynamic, contacts.laws.impact.exponent: 1.5, contacts.laws.impact.damping_depth_m: 1.0e-4, solver.step_s: 1.0e-5}
