"""Train runs end to end: every shipped train builds and runs a short horizon; CLI; summary contract."""

from __future__ import annotations

import json

import numpy as np
import pytest

from exudyn_coupler.cli import main as cli
from exudyn_coupler.api import run_train
from exudyn_coupler.results.result import Result
from exudyn_coupler.train.schema import TrainConfig
from exudyn_coupler.train.plan import plan_train
from exudyn_coupler.documents.paths import shipped_names

COUPLING_KEYS = {"kind", "max_tension_N", "max_tension_time_s", "max_compression_N", "max_compression_time_s",
                 "final_force_N"}


def _horizon(name: str) -> list[str]:
    # a detailed coupling makes the whole train step at its case's 1e-5 s: 20 ms are 2000 steps
    detailed = plan_train(TrainConfig.load(name)).detailed
    return (["solver.end_time_s=0.02", "solver.output_sample_s=0.005"] if detailed
            else ["solver.end_time_s=0.5", "solver.output_sample_s=0.05"])


@pytest.mark.parametrize("name", shipped_names("train"))
def test_shipped_train_runs_a_short_horizon(name, tmp_path):
    r = run_train(name, tmp_path, _horizon(name))
    assert r.completed
    assert all(np.all(np.isfinite(v)) for v in r.channels.values())
    summ = json.loads((tmp_path / "summary.json").read_text())
    n_v = summ["vehicles_count"]
    assert len(summ["couplings"]) == n_v - 1 and len(summ["vehicles"]) == n_v
    assert COUPLING_KEYS <= set(summ["couplings"][0])
    assert {"max_acceleration_m_s2", "max_jerk_m_s3"} <= set(summ["vehicles"][0])
    back = Result.load(tmp_path)
    np.testing.assert_array_equal(back["C1.force_N"], r["C1.force_N"])


def test_cli_train_command(tmp_path, monkeypatch, capsys):
    rc = cli.main(["train", "uniform_pull", "--out", str(tmp_path), "--quiet", "--set", "solver.end_time_s=1",
                   "--set", "outputs.timeseries_format=csv"])
    assert rc == 0
    out = capsys.readouterr().out
    assert "max_coupling_tension_N" in out and "load average" in out
    summ = json.loads((tmp_path / "summary.json").read_text())
    assert summ["status"] == "completed"
    # a train summary has none of the rig's keys, and states the machine's load beside the wall time
    assert not {"coupling", "model", "frequency_hz", "amplitude_N"} & set(summ)
    assert len(summ["machine"]["load_average"]) == 3
    # the series in the outputs format (CSV: a header row 'name [unit]'), and the figures; connections from 1
    head = (tmp_path / "timeseries.csv").read_text().splitlines()[0]
    assert head.startswith("time_s [s],") and "C1.force_N [N]" in head and "C0.force_N" not in head
    assert {"train_force_heatmap.png", "train_force_envelope.png", "train_couplings.png"} <= {
        p.name for p in tmp_path.glob("*.png")}
    assert summ["couplings"][0]["position"] == 1


def test_cli_train_bad_input_exits_2(tmp_path, monkeypatch, capsys):
    rc = cli.main(["train", "uniform_pull", "--out", str(tmp_path), "--set", "couplings.count=3"])
    assert rc == 2
    assert "couplings.count: does not match the consist" in capsys.readouterr().err


def test_a_failing_run_keeps_its_partial_data(tmp_path):
    from exudyn_coupler.errors import SolverError

    # a step far too large for a 1e15 N/m lock-up with no travel: Newton with the per-item elements' numerical
    # Jacobian cannot converge (the compiled lumped part's analytic Jacobian does, so the items are asked for)
    with pytest.raises(SolverError, match="uniform_pull.*stopped at t =") as info:
        run_train("uniform_pull", tmp_path, {"coupling_types.linear.locking": {"travel_m": 1e-6,
                                                                               "stiffness_N_per_m": 1e15},
                                             "solver.step_s": 0.5, "solver.output_sample_s": 0.5,
                                             "solver.end_time_s": 20.0, "solver.lumped_forces": "items"})
    assert info.value.partial_dir is not None
    assert json.loads((tmp_path / "summary.json").read_text())["status"] == "failed"


def test_train_figures_are_written(tmp_path):
    from exudyn_coupler.figures.train import coupling_forces, save_train_figures

    r = run_train("uniform_pull", None, ["solver.end_time_s=1"])
    assert coupling_forces(r).shape == (9, len(r.time_s))
    paths = save_train_figures(r, tmp_path)
    assert [p.name for p in paths] == ["train_force_heatmap.png", "train_force_envelope.png", "train_couplings.png"]
    assert all(p.stat().st_size > 1000 for p in paths)


def _detailed_train(extra=None):
    over = {"consist": [{"type": "loco"}, {"type": "wagon", "count": 2}], "couplings.count": 2,
            "notch_schedule": [{"time_s": 0.0, "notch": 8}], "initial.slack": "stretched",
            "solver.end_time_s": 0.02, "solver.output_sample_s": 1e-3}
    over.update(extra or {})
    return TrainConfig.load("freight_start_detailed", over)


def test_detailed_coupling_summary_and_prefixed_channels(tmp_path):
    r = run_train(_detailed_train(), tmp_path)
    summ = json.loads((tmp_path / "summary.json").read_text())
    det, lump = summ["couplings"]
    assert det["kind"] == "detailed" and lump["kind"] == "lumped"
    assert COUPLING_KEYS | {"max_coupler_tension_N", "max_coupler_compression_N", "cases"} <= set(det)
    assert summ["step_s"] == 1.0e-4 and summ["detailed_positions"] == [1]     # the train file's case step
    # the coupling force is the mean of its two gear forces; the final force is its last sample
    mean = 0.5 * (r["C1.front_gear_force_N"] + r["C1.rear_gear_force_N"])
    np.testing.assert_array_equal(r["C1.force_N"], mean)
    assert det["final_force_N"] == pytest.approx(float(mean[-1]))
    # stretched start under full notch: the coupling is in tension from the first steps; after 20 ms the
    # locomotive has moved a t^2 / 2 = 0.58 mm against the wagons, on two gears of k1 = 5.39 MN/m in series
    # (configs/draftgear/friction_freight.yaml): about 1.6 kN quasi-statically
    assert det["max_tension_N"] >= float(np.max(r["C1.force_N"])) > 1e3
    # the pair's own channels carry the coupling's prefix; the lumped coupling has none of them
    for name in ("C1.draft_gear_deflection_left_m", "C1.contact_force_left_coupler_x_N", "C1.coupler_left_angle_rad",
                 "C1.contact_CF5_on_knuckle_left_x_N"):
        assert name in r.channels and np.all(np.isfinite(r[name]))
    assert not any(k.startswith("C2.contact") for k in r.channels)
    assert r.metrics["max_penetration_m"] is not None


def test_two_detailed_couplings_each_read_their_own_contact_channels():
    """Each detailed coupling's CF1..CF6 columns are its own (they were read from one set of columns): the pull
    of the locomotive reaches the second coupling later, so in the first 20 ms its contact force stays far below
    the first's; and each total equals the sum of its own pairs."""
    r = run_train(_detailed_train({"couplings.positions": {1: "aar_e_detailed", 2: "aar_e_detailed"}}))
    x1, x2 = r["C1.contact_force_left_coupler_x_N"], r["C2.contact_force_left_coupler_x_N"]
    assert np.max(np.abs(x1)) > 1e3 and np.max(np.abs(x2)) < 0.1 * np.max(np.abs(x1))
    for c in ("C1", "C2"):
        pairs = [k for k in r.channels if k.startswith(f"{c}.contact_CF") and k.endswith("_on_left_coupler_x_N")]
        assert pairs
        np.testing.assert_allclose(sum(r[k] for k in pairs), r[f"{c}.contact_force_left_coupler_x_N"], rtol=1e-12,
                                   atol=1e-9)


def test_a_failing_detailed_train_keeps_its_partial_data(tmp_path):
    from exudyn_coupler.errors import SolverError

    # a penetration limit of 10 nm trips the run monitor as soon as the stretched pair is pulled (the pair
    # starts with its faces touching: the feature elements are placed to 1.3 nm)
    cfg = _detailed_train({"coupling_types.aar_e_detailed.case_overrides": {"contacts.penetration_limit_m": 1e-8}})
    with pytest.raises(SolverError, match=r"freight_start_detailed.*stopped at t =.*penetration") as info:
        run_train(cfg, tmp_path)
    assert info.value.item.startswith("C1.CF")
    summ = json.loads((tmp_path / "summary.json").read_text())
    assert summ["status"] == "failed" and summ["error_item"].startswith("C1.CF")
    assert 0 < summ["time_reached_s"] < 0.02
