# passenger coupling, detailed model, 400 kN at 5 Hz (use --set excitation.frequency_hz=0.5 for 0.5 Hz).
# At 0.5 Hz the paper reproduction runs this case at 5e-5 s (exudyn_coupler.reproduce.STEP_S; study
# convergence_05hz, docs/validation.md), coarser than the coupling's 2e-5 s (configs/base/common.yaml) that
# the case files use: add --set solver.step_s=5e-5 to a 0.5 Hz run to get the reproduction's numbers.
extends: base/passenger.yaml
case: passenger_detailed
description: passenger coupling, detailed model (Yadav & Vyas 2023, section 3)
model: detailed
