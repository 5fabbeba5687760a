# Excitation frequency 0.25-5 Hz, detailed vs conventional model, passenger and freight couplings:
# where does the conventional model stop reproducing the detailed model's peak reaction?
# 1.25 cycles per frequency: buff, draft, and buff again after crossing the free play (the run starts
# in the middle of it).  Used by notebooks/excitation_frequency.ipynb.  Cost: 10 s simulated per
# coupling and model (60-220 s wall per simulated second in the detailed model): 19 min on 2
# workers (measured).
name: excitation_frequency
description: 400 kN sine, 0.25-5 Hz, detailed vs conventional, passenger and freight
base: freight_detailed
overrides:
  excitation.cycles: 1.25
  # the Newton settings of the detailed cases until 2026-12-22 (tolerance 1e-6, 8 iterations per Jacobian), which
  # the rows published from this study used (the detailed cases' defaults are now 1e-5 and 2: study newton_ensemble)
  solver.newton_relative_tolerance: 1.0e-6
  solver.modified_newton_iterations: 8
cases:
  - {name: passenger, base: passenger_detailed}
  - {name: freight, base: freight_detailed}
grid:
  model: [detailed, conventional]
  excitation.frequency_hz: [0.25, 0.5, 1.0, 2.0, 3.0, 5.0]
