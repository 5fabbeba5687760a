# Where the detailed coupling sits along a short freight train in a start-up from bunched slack
# (issue 12): the same locomotive and three wagons with every coupling lumped, then with the
# coupling at position 1, 2 or 3 (connection n behind vehicle n) as the detailed E-type coupler pair of
# the freight case file. The table has one column per coupling and summary entry (coupling_1_kind,
# coupling_1_max_tension_N, ...), so the detailed coupling's peak stands beside the lumped peak at
# the same position in the all-lumped case.
# Cost: a detailed case steps the whole train at its detailed coupling's step (1e-4 s, from
# freight_start_detailed's case_overrides): 1.3-1.5 s of wall time per detailed case on one worker
# (2026-12-22, docs/studies.md); the all-lumped case 0.08 s.
name: train_detailed_position
description: loco + 3 wagons from bunched slack at full notch; the detailed coupling at positions 1-3
kind: train
base: freight_start_detailed      # freight_start_50 with the aar_e_detailed coupling type
overrides:
  consist: [{type: loco, count: 1}, {type: wagon, count: 3}]   # a short train: 3 couplings
  couplings.count: 3
  couplings.positions: {}         # all lumped unless a case names a position
  # full notch at once, not a notch every 2 s as in freight_start_50: the slack runs out coupling by
  # coupling about every 0.16 s (0.10, 0.27, 0.43 s measured in the lumped train), so all three
  # couplings are snatched within the horizon
  notch_schedule: [{time_s: 0.0, notch: 8}]
  solver.end_time_s: 0.8          # the last run-out peaks at 0.63 s (lumped)
  # the lumped couplings resolve the snatch at 1 ms (16 ms between two run-outs is 160 steps); a
  # detailed coupling makes the train step at its coupling's 1e-4 s anyway
  solver.step_s: 0.001
  # Exudyn's 8, not the 2 of freight_start_detailed: at this hard start 2 made the detailed cases slower
  # (2.1 / 2.6 s against 1.4 / 1.3 s at positions 2 / 3) and moved the gear peak at position 2 by +0.2 %
  solver.modified_newton_iterations: 8
  solver.output_sample_s: 0.002
cases:
  - {name: all_lumped}
  - {name: detailed_1, couplings.positions.1: aar_e_detailed}
  - {name: detailed_2, couplings.positions.2: aar_e_detailed}
  - {name: detailed_3, couplings.positions.3: aar_e_detailed}
