# freight coupling, detailed model, 400 kN at 5 Hz (use --set excitation.frequency_hz=0.5 for 0.5 Hz); the paper
# reproduction runs it as shipped at 5 Hz (2.5e-5 s, compiled contacts: configs/base/freight.yaml) and at 5e-5 s
# at 0.5 Hz (paper.reproduce.STEP_S).
extends: base/freight.yaml
case: freight_detailed
description: freight coupling, detailed model (Yadav & Vyas 2023, section 3)
model: detailed
solver:
  # Newton of the detailed cases: the compiled contacts' Jacobians are cheap, so a fresh one after 2 modified
  # iterations (Exudyn's default 8) and a residual reduced by 1e-5 (the conventional cases keep 1e-6 and 8,
  # which their sticking gears need) cost 45 % less per freight 5 Hz run and 30 % less at 0.5 Hz; over five
  # start positions per setting the reactions, deflections, velocities and the contact peaks' ranges are those
  # of 1e-6 and 8 (study newton_ensemble, docs/validation.md "Newton's settings of the detailed cases").
  newton_relative_tolerance: 1.0e-5
  modified_newton_iterations: 2
