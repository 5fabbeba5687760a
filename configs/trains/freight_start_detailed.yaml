# The 50-car start-up of freight_start_50 with the coupling behind the locomotive as the detailed
# coupler pair of the freight case file (E-type heads, knuckles, contacts CF1-CF5, friction gears with
# the car bodies as housings, the compiled contacts). The whole train then steps at its detailed coupling's
# step (1e-4 s, below; docs/trains.md); what the 60 s start-up costs is measured in docs/benchmarks.md.
extends: freight_start_50.yaml
name: freight_start_detailed
description: freight_start_50 with a detailed coupling at position 1 (behind the locomotive)
coupling_types:
  aar_e_detailed:
    kind: detailed
    case: freight_detailed
    # the train's gear (base/freight.yaml: the stateless friction-wedge gear blended over 5 mm/s) in place
    # of the case's sticking-state gear, so the detailed coupling and the lumped ones share one gear law
    # and differ only by the coupling model
    gear: friction
    # the contacts' Coulomb friction regularized over 1e-3 m/s instead of the paper's 1e-2 m/s: a regularized
    # friction holds a tangential load only while sliding at v_s F_t / (mu F_n), and this start-up holds 530 kN
    # of draft from 16 s on; at 1e-2 m/s the knuckles drift sideways at 0.14 mm/s until the pair jackknifes at
    # 17.5 s, at 1e-3 m/s 10-15 times slower (tests/verification/test_sustained_pull.py; docs/trains.md,
    # "Detailed couplings"). The paper's rig reverses its load every 0.1-1 s, where the drift does not add up.
    #
    # the train's step: 1e-4 s instead of the freight case's 2.5e-5 s, which resolves the rig's 4.4 m/s slack
    # impacts at 5 Hz; the impacts of this start-up are 0.07 m/s (0.3 m/s at a hard start). Over the 60 s, 1e-4 /
    # 5e-5 / 2.5e-5 s give every coupling's peak within 3.1e-4 of each other and the detailed one within 5e-8; at a
    # hard start (study train_detailed_position) the detailed gear peaks within 2e-4, its coupler contact peaks
    # within 0.3 % (docs/trains.md, "Detailed couplings"). 60 s take 2.4 min on one core instead of 9.7 min
    # (1.8 min with the modified Newton setting at the end).
    case_overrides:
      contacts.friction.parameters.stiction_velocity_m_s: 1.0e-3
      solver.step_s: 1.0e-4
couplings: {default: aar_e, count: 50, positions: {"1": aar_e_detailed}}   # position 1: behind the locomotive
# modified Newton: a new Jacobian after 2 iterations instead of Exudyn's 8 (docs/validation.md, "Modified
# Newton's iterations"): 106 s instead of 142 s of solve for the 60 s on an idle core, every coupling's peak
# tension within 9e-8 of the run with 8, the coupler angles within 0.4 %. This train has no gear with a
# sticking state (the detailed coupling's gear is the stateless `friction`), where the rig study found 2
# unsafe. Not for hard starts: study train_detailed_position keeps 8 (docs/trains.md, "Detailed couplings").
solver:
  modified_newton_iterations: 2
