"""The command line interface, end to end (short horizons)."""

from __future__ import annotations

import json
import re
import subprocess
import sys

import pytest

from exudyn_coupler.cli.main import main


def test_validate_ok_and_failure(capsys):
    assert main(["validate", "passenger_detailed", "freight_conventional"]) == 0
    assert "OK   passenger_detailed" in capsys.readouterr().out
    assert main(["validate", "passenger_detailed", "--set", "bodies.knuckle.mass_kg=-1"]) == 2
    assert "bodies.knuckle.mass_kg" in capsys.readouterr().err


def test_validate_studies_and_trains(capsys, tmp_path):
    """validate takes study and train files (and shipped names) too, and builds every model they make."""
    assert main(["validate", "feature_numerics", "uniform_pull", "train_detailed_position"]) == 0
    out = capsys.readouterr().out
    assert "OK   feature_numerics: study 'feature_numerics', 14 case(s) on case files, every model built" in out
    assert re.search(r"OK   uniform_pull: train 'uniform_pull', sha256 \w{12}, built \(\d+ Exudyn objects\)", out)
    assert "OK   train_detailed_position: study 'train_detailed_position', 4 case(s) on train files" in out
    study = tmp_path / "bad.yaml"
    study.write_text("name: bad\nbase: passenger_detailed\ncases:\n"
                     "  - {name: a, contacts.realization: feature, contacts.law: impact}\n"
                     "  - {name: b, excitation.cycles: 0.01}\n  - {name: c, contacts.feature.capture_m: 1.0e-4}\n")
    assert main(["validate", str(study)]) == 2
    err = capsys.readouterr().err
    assert f"FAIL configuration error: {study}: 2 of 3 case(s) do not build:" in err
    assert "case 'a, realization=feature, law=impact': " in err and "[set in the study] (got 'impact')" in err and "--set" not in err
    assert "case 'c, capture_m=0.0001': GeometryError: " in err
    assert main(["validate", "--no-build", str(study)]) == 0
    assert "3 case(s) on case files\n" in capsys.readouterr().out
    assert main(["validate", "feature_numeric"]) == 2
    assert "neither a file nor a shipped case, study or train; closest: ['feature_numerics'" in capsys.readouterr().err


def test_schema_is_json(tmp_path):
    out = tmp_path / "schema.json"
    assert main(["schema", "--out", str(out)]) == 0
    schema = json.loads(out.read_text())
    assert "excitation" in schema["properties"]


def test_geometry_and_draftgear_figures(tmp_path):
    assert main(["geometry", "passenger_detailed", "freight_detailed", "--out", str(tmp_path)]) == 0
    assert (tmp_path / "geometry_passenger_detailed.png").stat().st_size > 10_000
    assert main(["draftgear", "--out", str(tmp_path)]) == 0
    for name in ("fig11a_polymer_fit", "fig11b_friction_fit", "fig11c_polymer_surface", "fig11d_friction_surface"):
        assert (tmp_path / f"{name}.png").is_file()


def test_run_writes_results_and_animate(tmp_path):
    out = tmp_path / "run"
    assert main(["run", "passenger_detailed", "--out", str(out), "--quiet", "--set", "excitation.duration_s=0.012"]) == 0
    s = json.loads((out / "summary.json").read_text())
    assert s["case"] == "passenger_detailed" and s["status"] == "completed"
    assert s["metrics"]["max_longitudinal_contact_force_N"] > 0
    assert (out / "timeseries.npz").is_file()
    assert main(["animate", str(out), "--frames", "5", "--out", str(tmp_path / "a.gif")]) == 0
    assert (tmp_path / "a.gif").stat().st_size > 1000


def test_run_failure_exit_code(tmp_path, capsys):
    code = main(["run", "passenger_detailed", "--out", str(tmp_path), "--quiet", "--set", "excitation.duration_s=0.02",
                 "--set", "contacts.penetration_limit_m=2e-5", "--set", "contacts.penetration_check_period_s=1e-4"])
    assert code == 3
    assert "stopped at t =" in capsys.readouterr().err


def test_python_dash_m_entry_point():
    p = subprocess.run([sys.executable, "-m", "exudyn_coupler", "--version"], capture_output=True, text=True)
    assert p.returncode == 0 and "exudyn_coupler" in p.stdout


@pytest.mark.parametrize("cmd", ["reproduce", "animate", "run", "validate", "geometry", "draftgear", "schema"])
def test_help_of_every_command(cmd):
    with pytest.raises(SystemExit) as info:
        main([cmd, "--help"])
    assert info.value.code == 0


# --- argument checks of schema, animate and the API -----------------------------------------------------
def test_schema_out_a_folder_is_a_clear_error(tmp_path, capsys):
    assert main(["schema", "--out", str(tmp_path)]) == 2
    assert "is a folder; give a file name" in capsys.readouterr().err
    assert main(["schema", "--out", str(tmp_path / "no" / "such" / "s.json")]) == 2
    assert "does not exist" in capsys.readouterr().err


@pytest.mark.parametrize("extra,pattern", [(["--frames", "0"], "frames must be a positive integer"),
                                           (["--fps", "0"], "fps must be a positive number"),
                                           (["--magnify", "-1"], "magnify must be a positive number"),
                                           (["--out", "movie.avi"], r"must end in \.gif or \.mp4"),
                                           ([], r"summary\.json: missing")])
def test_animate_argument_errors_exit_2(tmp_path, capsys, extra, pattern):
    import re

    assert main(["animate", str(tmp_path), *extra]) == 2
    err = capsys.readouterr().err
    assert re.search(pattern, err) and "Traceback" not in err, err


def test_reproduce_unknown_figure_format_exits_2_before_running(tmp_path, capsys):
    with pytest.raises(SystemExit) as info:
        main(["reproduce", "--quick", "--out", str(tmp_path / "r"), "--figure-formats", "png,jpg"])
    err = capsys.readouterr().err
    assert info.value.code == 2 and "--figure-formats" in err and "unknown figure format(s) ['jpg']" in err, err
    assert not (tmp_path / "r").exists()


def test_animate_missing_folder_exits_2(tmp_path, capsys):
    assert main(["animate", str(tmp_path / "nothing-here")]) == 2
    assert "is not a result folder" in capsys.readouterr().err


@pytest.mark.parametrize("call,pattern", [
    (lambda api: api.run("passenger_conventional", out_dir=123), r"out_dir must be None or a folder path .* int"),
    (lambda api: api.run(42), r"config must be a CaseConfig, a shipped case name or a case file path"),
    (lambda api: api.run("passenger_conventional", overrides="excitation.cycles=1"), r"overrides must be a list"),
    (lambda api: api.run("passenger_conventional", progress="yes"), r"progress must be True or False"),
    (lambda api: api.load(None), r"name_or_path must be a shipped case name"),
    (lambda api: api.load("passenger_conventional", overrides={1: 2}), r"overrides keys must be key paths"),
    (lambda api: api.load_result(3.5), r"out_dir must be a result folder path"),
    (lambda api: api.plot_result(7), r"result must be a Result or a result folder path"),
])
def test_api_wrong_types_raise_clear_type_errors(call, pattern):
    from exudyn_coupler import api

    with pytest.raises(TypeError, match=pattern):
        call(api)


def test_api_run_checks_the_output_folder_before_building(tmp_path, monkeypatch):
    from exudyn_coupler import api
    from exudyn_coupler.errors import OutputError

    f = tmp_path / "a_file"
    f.write_text("x")

    def no_build(*a, **k):       # the check must come before any model is built or solved
        raise AssertionError("the model was built although the output folder is unusable")

    import exudyn_coupler.model.rig as rig
    monkeypatch.setattr(rig, "build_rig", no_build)
    for bad in (f, f / "below"):
        with pytest.raises(OutputError, match="a_file"):
            api.run("passenger_conventional", out_dir=bad)


def test_csv_run_replaces_an_older_npz_and_loads(tmp_path):
    import pandas as pd

    from exudyn_coupler import api

    out = tmp_path / "run"
    short = ["--quiet", "--set", "excitation.duration_s=0.004", "--set", "solver.user_functions=symbolic"]
    assert main(["run", "passenger_conventional", "--out", str(out), *short]) == 0
    assert (out / "timeseries.npz").is_file()
    assert main(["run", "passenger_conventional", "--out", str(out), *short,
                 "--set", "outputs.timeseries_format=csv", "--set", "excitation.amplitude_N=2e5"]) == 0
    assert not (out / "timeseries.npz").exists()
    r = api.load_result(out)
    assert r.meta["amplitude_N"] == 2e5 and r.units["excitation_force_N"] == "N"
    df = pd.read_csv(out / "timeseries.csv")
    assert "excitation_force_N [N]" in df.columns and all(dt.kind == "f" for dt in df.dtypes)
    assert r.uniform                         # fixed step dividing the sample period (results.py notes)
