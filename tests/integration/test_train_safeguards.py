"""Trains as safe as cases: the outputs section with every format (``.mat`` names mapped), the size bound and the
build lines of a large consist, notches beyond the locomotive's, and the messages of a careless train file.

Signals, a bad ``--out``, a full disk, kill -9 and two processes on one folder are the careless-user checklist
(``test_careless_user.py``).
"""

from __future__ import annotations

import json

import numpy as np
import pytest
from scipy.io import loadmat

from exudyn_coupler import api
from exudyn_coupler.errors import ConfigError
from exudyn_coupler.model.train import BUILD_NOTE_VEHICLES, build_train
from exudyn_coupler.results.files import TIMESERIES_FORMATS
from exudyn_coupler.results.result import Result
from exudyn_coupler.train.checks import MAX_VEHICLES
from exudyn_coupler.train.schema import TrainConfig

SHORT = {"solver.end_time_s": 0.2, "solver.output_sample_s": 0.02}


def _consist(n: int) -> dict:
    return {"consist": [{"type": "puller", "count": 1}, {"type": "car", "count": n - 1}], "couplings.count": n - 1}


@pytest.mark.parametrize("fmt", sorted(TIMESERIES_FORMATS))
def test_a_train_saves_in_every_format_of_its_outputs_section(fmt, tmp_path):
    r = api.run_train("uniform_pull", tmp_path, {**SHORT, "outputs.timeseries_format": fmt})
    manifest = json.loads((tmp_path / "manifest.json").read_text())
    assert manifest["timeseries_format"] == fmt and manifest["what"] == "train" and manifest["case"] == "uniform_pull"
    assert (tmp_path / TIMESERIES_FORMATS[fmt].file).is_file()
    back = Result.load(tmp_path)
    assert sorted(back.channels) == sorted(r.channels)            # the dotted names come back as they were
    for k, v in r.channels.items():
        np.testing.assert_allclose(back[k], v, rtol=1e-12, atol=0)
        assert back.units[k] == r.units[k]


def test_the_mat_file_has_valid_matlab_names_and_records_the_mapping(tmp_path):
    r = api.run_train("uniform_pull", tmp_path, {**SHORT, "outputs.timeseries_format": "mat"})
    d = loadmat(tmp_path / "timeseries.mat", simplify_cells=True)
    variables = [k for k in d if not k.startswith("__") and k not in ("units", "descriptions", "channel_names")]
    assert all(v.isidentifier() and "." not in v and len(v) <= 63 for v in variables)
    assert d["channel_names"]["V1_speed_m_s"] == "V1.speed_m_s"
    assert sorted(d["channel_names"].values()) == sorted(k for k in r.channels if not k.isidentifier())
    assert d["units"]["C1_force_N"] == "N"
    np.testing.assert_array_equal(np.ravel(d["C1_force_N"]), r["C1.force_N"])


def test_matlab_names_stay_unique_and_short():
    from exudyn_coupler.results.files import matlab_names

    names = matlab_names(["a.b", "a_b", "1x", "x" * 80, "x" * 80 + ".y", "ok"])
    assert names["a_b"] != names["a.b"] and names["1x"] == "x1x" and names["ok"] == "ok"
    assert len(set(names.values())) == 6 and all(len(v) <= 63 and v.isidentifier() for v in names.values())


def test_outputs_node_states_and_progress_are_read_from_a_train_file():
    cfg = TrainConfig.load("uniform_pull", {"outputs.node_states": False, "outputs.progress": False})
    assert cfg.outputs.node_states is False and cfg.outputs.progress is False
    with pytest.raises(ConfigError, match=r"outputs\.timeseries_format: Input should be 'npz', 'npz_compressed', 'csv', 'mat' or "
                                          r"'netcdf' \[set in --set\] \(got 'xls'\)"):
        TrainConfig.load("uniform_pull", {"outputs.timeseries_format": "xls"})


def test_a_consist_beyond_the_maximum_is_refused_under_its_key_path_at_once():
    import time

    t0 = time.perf_counter()
    with pytest.raises(ConfigError, match=rf"consist\[1\]\.count: the consist has 1000000 vehicles, more than the "
                                          rf"{MAX_VEHICLES} a train file may have .*\(got 999999\)"):
        TrainConfig.load("uniform_pull", _consist(1_000_000))
    assert time.perf_counter() - t0 < 5.0                  # nothing is planned or built for it
    TrainConfig.load("uniform_pull", _consist(MAX_VEHICLES))   # the maximum itself is allowed


def test_a_large_consist_says_when_its_build_starts_and_ends():
    lines: list = []
    n = BUILD_NOTE_VEHICLES + 50
    built = build_train(TrainConfig.load("uniform_pull", {**_consist(n), **SHORT}), notes=lines.append)
    assert lines[0] == f"building train 'uniform_pull': {n} vehicles, {n - 1} couplings"
    assert lines[1].startswith("built train 'uniform_pull' in ") and f"({n} coordinates)" in lines[1]
    quiet: list = []
    build_train(TrainConfig.load("uniform_pull", SHORT), notes=quiet.append)      # 10 vehicles: nothing to say
    assert quiet == [] and built.mbs.systemData.ODE2Size() == n


def test_the_cli_prints_the_build_lines_of_a_large_consist(tmp_path):
    from careless_user import cli

    n = BUILD_NOTE_VEHICLES + 50
    p = cli(["train", "uniform_pull", "--out", tmp_path, "--set", f"couplings.count={n - 1}",
             "--set", f"consist.1.count={n - 1}", "--set", "solver.end_time_s=0.02"])
    assert p.returncode == 0, p.stderr
    assert f"uniform_pull: building train 'uniform_pull': {n} vehicles" in p.stderr


def test_a_notch_beyond_the_locomotive_is_an_error_not_150_percent():
    with pytest.raises(ConfigError, match=r"notch_schedule\[1\]\.notch: beyond the 8 notches of locomotive type "
                                          r"'constant_force' .* scale the tractive effort to 150 % .*\(got 12\.0\)"):
        TrainConfig.load("uniform_pull", {"notch_schedule": [{"time_s": 0.0, "notch": 8}, {"time_s": 1.0, "notch": 12}]})
    with pytest.raises(ConfigError, match=r"notch_schedule\[0\]\.notch: a dynamic brake notch, but locomotive type "
                                          r"'constant_force' has no dynamic_brake curve"):
        TrainConfig.load("uniform_pull", {"notch_schedule": [{"time_s": 0.0, "notch": -2}]})
    TrainConfig.load("uniform_pull", {"notch_schedule": [{"time_s": 0.0, "notch": 8}]})


def test_booleans_are_refused_in_train_files():
    with pytest.raises(ConfigError, match=r"vehicle_types\.car\.mass_kg: expected a number, got a boolean"):
        TrainConfig.load("uniform_pull", ["vehicle_types.car.mass_kg=true"])
    with pytest.raises(ConfigError, match=r"solver\.end_time_s: expected a number, got a boolean"):
        TrainConfig.load("uniform_pull", ["solver.end_time_s=true"])


def test_an_unknown_default_coupling_is_a_message_in_load_validate_and_studies():
    for call in (lambda: TrainConfig.load("uniform_pull", ["couplings.default=nope"]),
                 lambda: api.validate("uniform_pull", ["couplings.default=nope"]),
                 lambda: api.study_from_dict({"base": "uniform_pull", "overrides": {"couplings.default": "nope"}})
                 .expand()):
        with pytest.raises(ConfigError, match=r"couplings\.default: unknown coupling type; did you mean \['linear'\]"):
            call()


def test_a_train_file_extends_a_shipped_train_by_its_file_name(tmp_path):
    f = tmp_path / "mine.yaml"
    f.write_text("extends: uniform_pull.yaml\nname: mine\n")
    assert TrainConfig.load(f).name == "mine"


def test_unknown_keys_of_named_sections_list_that_sections_keys():
    with pytest.raises(ConfigError, match=r"vehicle_types\.car\.masss_kg: unknown key; did you mean \['mass_kg'\]\? "
                                          r"valid keys here: \['mass_kg', 'length_m'"):
        TrainConfig.load("uniform_pull", ["vehicle_types.car.masss_kg=3"])
    with pytest.raises(ConfigError, match=r"gears\.damped_linear\.foo: unknown key; valid keys here: \['file', 'side'"):
        TrainConfig.load("uniform_pull", ["gears.damped_linear.foo=3"])


def test_a_consist_entry_is_set_by_its_index_where_count_is_listed_as_valid():
    cfg = TrainConfig.load("uniform_pull", ["consist.1.count=3", "couplings.count=3"])
    assert cfg.vehicles() == ["puller", "car", "car", "car"]
    assert TrainConfig.load("uniform_pull", ["consist[1].count=4", "couplings.count=4"]).vehicles().count("car") == 4
    with pytest.raises(ConfigError, match=r"override 'consist\.5\.count': 'consist' is a list of 2 entries, so the "
                                          r"part after it is an index 0\.\.1"):
        TrainConfig.load("uniform_pull", ["consist.5.count=3"])
    st = api.study_from_dict({"base": "uniform_pull", "grid": {"consist.1.count": [3, 4]},
                              "zip": {"couplings.count": [3, 4]}})
    with pytest.raises(ConfigError, match=r"couplings\.count: .* does not match the consist"):
        st.expand()                                          # grid x zip: two of the four do not match
    ok = api.study_from_dict({"base": "uniform_pull", "zip": {"consist.1.count": [3, 4], "couplings.count": [3, 4]}})
    assert [len(c.config.vehicles()) for c in ok.expand()] == [4, 5]
    with pytest.raises(ConfigError, match=r"grid\.consist\.count: 'consist' is a list: the part after it is an "
                                          r"entry's index, e.g\. consist\.0\.count"):
        api.study_from_dict({"base": "uniform_pull", "grid": {"consist.count": [3, 4]}})


def test_a_bad_case_overrides_value_names_the_train_file_not_set(tmp_path):
    f = tmp_path / "det.yaml"
    f.write_text("extends: freight_start_detailed.yaml\nname: det\ncoupling_types:\n  aar_e_detailed:\n"
                 "    case_overrides: {solver.step_s: abc}\n")
    with pytest.raises(ConfigError) as info:
        TrainConfig.load(f)
    msg = str(info.value)
    assert "coupling_types.aar_e_detailed.case: the case file does not load" in msg
    assert f"solver.step_s: Input should be a valid number, unable to parse string as a number [set in " \
           f"coupling_types.aar_e_detailed.case_overrides of {f}]" in msg
    assert "--set" not in msg


def test_case_overrides_from_two_train_files_are_each_named_by_their_own(tmp_path):
    # a train extending another one adds to its detailed coupling's case_overrides: each bad value is reported
    # with the file that set it, not with the first file that has the section
    parent, child = tmp_path / "parent.yaml", tmp_path / "child.yaml"
    parent.write_text("extends: freight_start_detailed.yaml\nname: parent\ncoupling_types:\n  aar_e_detailed:\n"
                      "    case_overrides: {slacks.d_lk_m: -1.0}\n")
    child.write_text("extends: parent.yaml\nname: child\ncoupling_types:\n  aar_e_detailed:\n"
                     "    case_overrides: {solver.step_s: abc}\n")
    with pytest.raises(ConfigError) as info:
        TrainConfig.load(child)
    msg = str(info.value)
    assert f"slacks.d_lk_m: Input should be greater than or equal to 0 [set in coupling_types.aar_e_detailed." \
           f"case_overrides of {parent}]" in msg
    assert f"solver.step_s: Input should be a valid number, unable to parse string as a number [set in " \
           f"coupling_types.aar_e_detailed.case_overrides of {child}]" in msg
    # and the shipped file's own override is still applied under both
    ok = tmp_path / "ok.yaml"
    ok.write_text("extends: freight_start_detailed.yaml\nname: ok\ncoupling_types:\n  aar_e_detailed:\n"
                  "    case_overrides: {solver.step_s: 1.0e-5}\n")
    assert TrainConfig.load(ok).coupling_types["aar_e_detailed"].case_overrides == {
        "contacts.friction.parameters.stiction_velocity_m_s": 1.0e-3, "solver.step_s": 1.0e-5}


def test_differing_contact_sections_name_both_files_and_the_keys(tmp_path):
    from exudyn_coupler.documents.paths import resolve

    other = tmp_path / "freight_detailed.yaml"           # the same case name in another file
    other.write_text(f"extends: {resolve('case', 'freight_detailed')}\ncontacts:\n  friction: {{parameters: "
                     "{mu_d: 0.2}}\n")
    with pytest.raises(ConfigError) as info:
        TrainConfig.load("freight_start_detailed", {"coupling_types.aar_e_detailed.case": ["freight_detailed",
                                                                                           str(other)]})
    msg = str(info.value)
    assert f"the rear unit's case 'freight_detailed' ({other}) differ at contacts.friction.parameters.mu_d" in msg
    assert msg.count(" differ at ") == 1 and "'freight_detailed' and 'freight_detailed'" not in msg


@pytest.mark.parametrize("name", ["a\x00b", "tab\there", "../x", " "])
def test_names_must_be_printable_file_names(name):
    with pytest.raises(ConfigError, match=r"case: .*the name must"):
        api.load("passenger_detailed", {"case": name})
    with pytest.raises(ConfigError, match=r"name: .*the name must"):
        api.load_train("uniform_pull", {"name": name})
