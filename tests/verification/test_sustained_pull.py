"""A sustained pull on the detailed freight coupling: the regularized contact friction creeps.

Coulomb friction regularized over the stiction velocity v_s (``contacts.friction.parameters.
stiction_velocity_m_s``; the paper's 1e-2 m/s) holds a tangential load F_t < mu F_n only while the
faces slide at v = v_s F_t / (mu F_n). Under a constant pull the knuckles and the couplers therefore
drift sideways at a rate proportional to v_s, which the paper's rig never shows (its load reverses
every 0.1-1 s) and a train start-up does (tens of seconds at the adhesion limit): at 1e-2 m/s the
coupling of ``freight_start_detailed`` drifts until it jackknifes at 17.5 s (docs/trains.md,
"Detailed couplings"), hence that train's 1e-3 m/s. Slow: two runs of 3 s simulated, about 16 s each.
"""

from __future__ import annotations

import numpy as np
import pytest

from exudyn_coupler.config.schema import CaseConfig
from exudyn_coupler.model.rig import run_case

pytestmark = pytest.mark.slow

PULL_N = 530.0e3                     # the draft freight_start_detailed holds from 16 s on (the adhesion limit)
DRIFTING = ("pose_knuckle_left_y", "pose_knuckle_right_y", "coupler_left_angle_rad", "coupler_right_angle_rad")


def _drift_rates(tmp_path, stiction_velocity: float) -> tuple[dict, object]:
    """Rates [unit/s] of the lateral knuckle positions and the coupler angles over the hold (1-3 s)."""
    pull = tmp_path / "pull.csv"
    pull.write_text(f"time_s,force_N\n0,0\n0.5,{PULL_N}\n3,{PULL_N}\n")
    cfg = CaseConfig.load("freight_detailed", ["excitation.form=timeseries", f"excitation.file={pull}",
                                               "excitation.duration_s=3.0",
                                               f"contacts.friction.parameters.stiction_velocity_m_s={stiction_velocity}"])
    r = run_case(cfg)
    assert r.meta["status"] == "completed"
    t = r.time_s
    i1, i3 = np.argmin(np.abs(t - 1.0)), np.argmin(np.abs(t - 3.0))
    return {ch: (r[ch][i3] - r[ch][i1]) / (t[i3] - t[i1]) for ch in DRIFTING}, r


def test_a_sustained_pull_creeps_in_proportion_to_the_stiction_velocity(tmp_path):
    paper, r_paper = _drift_rates(tmp_path, 1.0e-2)
    tenth, r_tenth = _drift_rates(tmp_path, 1.0e-3)
    for r in (r_paper, r_tenth):                       # the pull is held: the reaction is the pull
        assert abs(abs(r["reaction_fixed_housing_N"][-1]) - PULL_N) < 0.01 * PULL_N
    # the paper's v_s: the knuckles drift by a tenth of a millimetre per second (measured 0.10-0.11 mm/s)
    assert abs(paper["pose_knuckle_left_y"]) > 0.05e-3
    for ch in DRIFTING:
        # the same tangential loads, a tenth of the regularization: the same direction, a tenth of the rate
        # (measured 10.5-14.6 times less)
        assert np.sign(paper[ch]) == np.sign(tenth[ch]), ch
        assert 5.0 < paper[ch] / tenth[ch] < 20.0, (ch, paper[ch], tenth[ch])
