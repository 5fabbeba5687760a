# The freight 5 Hz step over an ensemble of start positions: with the detailed cases' Newton settings (1e-5, 2
# iterations per Jacobian) the first impact's contact peak is within 0.08 % at 5e-5 s of 2.5e-5 s (it was 3.7 % off
# with 1e-6 and 8; docs/validation.md, "Convergence"), so the step could double. Over five cycles the burst peaks
# are chaotic: this compares the two steps' ranges over 15 initial slack positions (0.15-0.85), as the study
# newton_ensemble compares the Newton settings. The 2.5e-5 s cases are those of newton_ensemble (tol1e-5_it2).
# Cost: 30 runs, about 3 minutes on 2 idle cores (the 5e-5 s runs 5.7 s each with both cores busy, the 2.5e-5 s ones
# about twice that; 2026-12-22).
name: freight_step_ensemble
description: freight detailed 5 Hz, five cycles, 15 start positions at the shipped 2.5e-5 s and at 5e-5 s
base: freight_detailed
overrides:
  excitation.frequency_hz: 5.0
  excitation.cycles: 5
cases:
  - {name: step_2.5e-05_s0.15, solver.step_s: 2.5e-05, initial.slack_position: 0.15}
  - {name: step_2.5e-05_s0.2, solver.step_s: 2.5e-05, initial.slack_position: 0.2}
  - {name: step_2.5e-05_s0.25, solver.step_s: 2.5e-05, initial.slack_position: 0.25}
  - {name: step_2.5e-05_s0.3, solver.step_s: 2.5e-05, initial.slack_position: 0.3}
  - {name: step_2.5e-05_s0.35, solver.step_s: 2.5e-05, initial.slack_position: 0.35}
  - {name: step_2.5e-05_s0.4, solver.step_s: 2.5e-05, initial.slack_position: 0.4}
  - {name: step_2.5e-05_s0.45, solver.step_s: 2.5e-05, initial.slack_position: 0.45}
  - {name: step_2.5e-05_s0.5, solver.step_s: 2.5e-05, initial.slack_position: 0.5}
  - {name: step_2.5e-05_s0.55, solver.step_s: 2.5e-05, initial.slack_position: 0.55}
  - {name: step_2.5e-05_s0.6, solver.step_s: 2.5e-05, initial.slack_position: 0.6}
  - {name: step_2.5e-05_s0.65, solver.step_s: 2.5e-05, initial.slack_position: 0.65}
  - {name: step_2.5e-05_s0.7, solver.step_s: 2.5e-05, initial.slack_position: 0.7}
  - {name: step_2.5e-05_s0.75, solver.step_s: 2.5e-05, initial.slack_position: 0.75}
  - {name: step_2.5e-05_s0.8, solver.step_s: 2.5e-05, initial.slack_position: 0.8}
  - {name: step_2.5e-05_s0.85, solver.step_s: 2.5e-05, initial.slack_position: 0.85}
  - {name: step_5.0e-05_s0.15, solver.step_s: 5.0e-05, initial.slack_position: 0.15}
  - {name: step_5.0e-05_s0.2, solver.step_s: 5.0e-05, initial.slack_position: 0.2}
  - {name: step_5.0e-05_s0.25, solver.step_s: 5.0e-05, initial.slack_position: 0.25}
  - {name: step_5.0e-05_s0.3, solver.step_s: 5.0e-05, initial.slack_position: 0.3}
  - {name: step_5.0e-05_s0.35, solver.step_s: 5.0e-05, initial.slack_position: 0.35}
  - {name: step_5.0e-05_s0.4, solver.step_s: 5.0e-05, initial.slack_position: 0.4}
  - {name: step_5.0e-05_s0.45, solver.step_s: 5.0e-05, initial.slack_position: 0.45}
  - {name: step_5.0e-05_s0.5, solver.step_s: 5.0e-05, initial.slack_position: 0.5}
  - {name: step_5.0e-05_s0.55, solver.step_s: 5.0e-05, initial.slack_position: 0.55}
  - {name: step_5.0e-05_s0.6, solver.step_s: 5.0e-05, initial.slack_position: 0.6}
  - {name: step_5.0e-05_s0.65, solver.step_s: 5.0e-05, initial.slack_position: 0.65}
  - {name: step_5.0e-05_s0.7, solver.step_s: 5.0e-05, initial.slack_position: 0.7}
  - {name: step_5.0e-05_s0.75, solver.step_s: 5.0e-05, initial.slack_position: 0.75}
  - {name: step_5.0e-05_s0.8, solver.step_s: 5.0e-05, initial.slack_position: 0.8}
  - {name: step_5.0e-05_s0.85, solver.step_s: 5.0e-05, initial.slack_position: 0.85}
