# Coupler mass from 5 % to 150 % of nominal (195 kg for the E-type coupler), in the detailed and the
# conventional model of the freight coupling.  The conventional model scales every mass by
# conventional.mass_fraction (paper: 5 %), so its coupler weighs 5 % of the value set here; the
# detailed model at 5 % has the conventional model's coupler mass with the real contact geometry.
# Used by notebooks/coupler_mass.ipynb.  Cost: 8 detailed and 8 conventional runs of 0.4 s simulated
# (2 cycles): 11 min on 2 workers (measured).
name: coupler_mass
description: freight coupling, 400 kN at 5 Hz; coupler mass 5-150 % of nominal, detailed and conventional
base: freight_detailed
overrides:
  excitation.frequency_hz: 5.0
  excitation.cycles: 2
  # the Newton settings of the detailed cases until 2026-12-22 (tolerance 1e-6, 8 iterations per Jacobian), which
  # the rows published from this study used (the detailed cases' defaults are now 1e-5 and 2: study newton_ensemble)
  solver.newton_relative_tolerance: 1.0e-6
  solver.modified_newton_iterations: 8
grid:
  model: [detailed, conventional]
  bodies.coupler.mass_kg: {scale: [0.05, 0.1, 0.25, 0.5, 0.75, 1.0, 1.25, 1.5]}
