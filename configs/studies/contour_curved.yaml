# Shipped (straight) against curved contours for both detailed 5 Hz cases over five
# cycles: the curved files add S-curved knuckle noses, crowned pulling lugs, a curved guard arm (E-type)
# and a pin protector that carries draft load (geometry/h_type_curved.yaml, geometry/e_type_curved.yaml,
# docs/assumptions.md "Curved contours"). Same slacks, same free play, same step as shipped.
# Cost: 4 detailed runs of 1 s simulated; 0.2 s runs took 4-12 s each on the shared machine, so about
# 2-4 minutes on 2 idle cores (the curved freight case is the slowest: 34 contact points per knuckle).
name: contour_curved
description: detailed models at 5 Hz, five cycles; shipped against curved contours
base: passenger_detailed          # each case names its own base
overrides:
  excitation.frequency_hz: 5.0
  excitation.cycles: 5
  # the Newton settings of the detailed cases until 2026-12-22 (tolerance 1e-6, 8 iterations per Jacobian), which
  # the rows published from this study used (the detailed cases' defaults are now 1e-5 and 2: study newton_ensemble)
  solver.newton_relative_tolerance: 1.0e-6
  solver.modified_newton_iterations: 8
cases:
  - {name: passenger_shipped, base: passenger_detailed, geometry.contour: h_type.yaml}
  - {name: passenger_curved, base: passenger_detailed, geometry.contour: h_type_curved.yaml}
  - {name: freight_shipped, base: freight_detailed, geometry.contour: e_type.yaml}
  - {name: freight_curved, base: freight_detailed, geometry.contour: e_type_curved.yaml}
