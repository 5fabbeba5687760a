# freight coupling, detailed model, 400 kN at 5 Hz (use --set excitation.frequency_hz=0.5 for 0.5 Hz).
# At 0.5 Hz the paper reproduction runs this case at 2e-5 s (exudyn_coupler.reproduce.STEP_S; study
# convergence_05hz, docs/validation.md), coarser than the coupling's 1e-5 s (configs/base/freight.yaml) that
# the case files use: add --set solver.step_s=2e-5 to a 0.5 Hz run to get the reproduction's numbers.
extends: base/freight.yaml
case: freight_detailed
description: freight coupling, detailed model (Yadav & Vyas 2023, section 3)
model: detailed
