# passenger coupling, detailed model, 400 kN at 5 Hz (use --set excitation.frequency_hz=0.5 for 0.5 Hz); the
# paper reproduction runs it as shipped at both frequencies (1e-4 s, compiled contacts: configs/base/common.yaml).
extends: base/passenger.yaml
case: passenger_detailed
description: passenger coupling, detailed model (Yadav & Vyas 2023, section 3)
model: detailed
solver:
  # Newton of the detailed cases: the compiled contacts' Jacobians are cheap, so a fresh one after 2 modified
  # iterations (Exudyn's default 8) and a residual reduced by 1e-5 (the conventional cases keep 1e-6 and 8)
  # cost 21 % less per passenger 5 Hz run, nothing at 0.5 Hz; over five start positions per setting the
  # reactions, deflections, velocities and the contact peaks' ranges are those of 1e-6 and 8 (study
  # newton_ensemble, docs/validation.md "Newton's settings of the detailed cases").
  newton_relative_tolerance: 1.0e-5
  modified_newton_iterations: 2
