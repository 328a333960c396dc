"""bipedsim.run: the same run as `bipedsim run`, its log as NumPy arrays and its summary as a
dict; overrides through the same path as --set; input errors as exceptions, a diverged run as
completed False."""
import json
import math
import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

import bipedsim
from conftest import PAPER_STAND, cli, read_log_csv

# Long enough to land (the drop of 0.10 m takes 0.14 s) and settle a little; CVODE as written.
SHORT = {"duration_s": 0.3}
# Figures of the machine, not of the run.
WALL_CLOCK = {"wall_time_s", "realtime_factor"}


@pytest.fixture(scope="module")
def short_stand():
    return bipedsim.run(PAPER_STAND, set=SHORT)


@pytest.fixture(scope="module")
def cli_short_stand(tmp_path_factory):
    out = tmp_path_factory.mktemp("cli_stand")
    cli("run", PAPER_STAND, "--set", "duration_s=0.3", "--no-report", "--out", out)
    header, rows = read_log_csv(out / "log.csv")
    with open(out / "summary.json") as f:
        summary = json.load(f)
    return header, rows, summary


def test_log_columns_have_one_value_a_sample(short_stand):
    r = short_stand
    assert r.summary["completed"] is True
    rows = r.summary["rows"]
    # 500 Hz over 0.3 s: the initial state and 150 samples.
    assert rows == 151
    assert list(r.log) == r.columns
    for name, values in r.log.items():
        assert values.shape == (rows,), name
        assert values.dtype == np.float64
    assert r.log["time_s"][0] == 0.0
    assert r.log["time_s"][-1] == pytest.approx(0.3, abs=1e-12)
    assert r.out is None


def test_same_log_and_summary_as_the_cli(short_stand, cli_short_stand):
    header, rows, summary = cli_short_stand
    assert short_stand.columns == header
    # The CLI's log.csv holds shortest round-trip numbers: the same doubles, bit for bit.
    for k, name in enumerate(header):
        column = short_stand.log[name]
        assert len(column) == len(rows)
        for i in (0, len(rows) // 2, len(rows) - 1):
            cli_value = rows[i][k]
            assert column[i] == cli_value or (math.isnan(column[i]) and math.isnan(cli_value)), \
                (name, i)
    mine = {k: v for k, v in short_stand.summary.items() if k not in WALL_CLOCK}
    theirs = {k: v for k, v in summary.items() if k not in WALL_CLOCK}
    assert mine == theirs


def test_the_summary_holds_the_run_figures(short_stand):
    s = short_stand.summary
    assert s["scenario"] == "paper_stand"
    assert s["overrides"] == ["duration_s=0.3"]
    assert s["fell"] is False
    ankle = s["joints"]["ankle_r"]
    torque = short_stand.log["ankle_r_torque_Nm"]
    # The torque's extremes are over every step, the logged samples among them: at least the
    # log's (the drop's landing falls between two samples).
    assert ankle["torque_peak_abs_Nm"] >= np.abs(torque).max()
    assert ankle["torque_min_Nm"] <= torque.min()
    # Both feet land: every sole point touches down at least once.
    assert all(c["touchdowns"] >= 1 for c in s["contacts"].values())


def first_touchdown_s(r):
    """Time of the first log sample with a sole point in contact."""
    points = [c for c in r.columns if c.endswith("_contact") and not c.startswith("foot_")]
    assert len(points) == 6  # heel, centre, toe of each foot
    touching = np.any([r.log[c] > 0.5 for c in points], axis=0)
    assert touching.any()
    return r.log["time_s"][np.argmax(touching)]


def test_an_override_changes_the_result(short_stand):
    higher = bipedsim.run(PAPER_STAND, set={**SHORT, "initial.q.z_hip": 1.05})
    assert higher.summary["overrides"] == ["duration_s=0.3", "initial.q.z_hip=1.05"]
    assert higher.log["z_hip"][0] == 1.05
    # Soles 0.85 m below the hip: a free fall of 0.10 m (as written) and of 0.20 m, sqrt(2 h / g),
    # seen at the first 500 Hz sample after it (up to 2 ms late).
    for r, drop in ((short_stand, 0.10), (higher, 0.20)):
        fall = np.sqrt(2.0 * drop / 9.81)
        assert fall <= first_touchdown_s(r) <= fall + 2e-3 + 1e-9


def test_values_convert_as_the_cli_text_would():
    # A float, an int, a bool and a YAML map given as a dict: each as --set would carry it.
    r = bipedsim.run(PAPER_STAND, set={"duration_s": 0.02, "output.rate_hz": 1000,
                                       "servos.enabled": True,
                                       "integrator": {"type": "rk4", "dt_s": 2e-5}})
    assert r.summary["overrides"] == ["duration_s=0.02", "output.rate_hz=1000",
                                      "servos.enabled=true",
                                      'integrator={"type": "rk4", "dt_s": 2e-05}']
    assert r.summary["integrator"] == "rk4"
    assert r.summary["dt_s"] == 2e-5
    assert r.summary["rows"] == 21
    listed = bipedsim.run(PAPER_STAND, set=["duration_s=0.02", "output.rate_hz=1000",
                                           "integrator={type: rk4, dt_s: 2e-5}"])
    assert np.array_equal(listed.log["z_hip"], r.log["z_hip"])


def test_out_keeps_the_files_and_refuses_to_overwrite(tmp_path):
    out = tmp_path / "stand"
    r = bipedsim.run(PAPER_STAND, set={"duration_s": 0.05}, out=out)
    assert r.out == str(out)
    header, rows = read_log_csv(out / "log.csv")
    assert header == r.columns and len(rows) == r.summary["rows"]
    assert np.array_equal(rows[-1], [r.log[n][-1] for n in header], equal_nan=True)
    with pytest.raises(bipedsim.InputError, match="--force"):
        bipedsim.run(PAPER_STAND, set={"duration_s": 0.05}, out=out)
    again = bipedsim.run(PAPER_STAND, set={"duration_s": 0.1}, out=out, force=True)
    assert again.summary["rows"] == 51


def test_without_out_nothing_is_left_behind(tmp_path, monkeypatch):
    # The temporary folder is made under $TMPDIR: here an empty folder of this test's own (other
    # tests may run at the same time and have theirs under /tmp).
    monkeypatch.setenv("TMPDIR", str(tmp_path))
    r = bipedsim.run(PAPER_STAND, set={"duration_s": 0.01})
    assert r.summary["rows"] == 6
    assert list(tmp_path.iterdir()) == []
    monkeypatch.setenv("TMPDIR", str(tmp_path / "missing"))
    with pytest.raises(bipedsim.InputError, match="temporary folder"):
        bipedsim.run(PAPER_STAND, set={"duration_s": 0.01})


def test_a_scenario_loads_once_and_runs():
    s = bipedsim.load_scenario(PAPER_STAND, set={"duration_s": 0.02})
    assert s.name == "paper_stand"
    assert s.duration_s == 0.02
    assert s.integrator == "rosenbrock2"  # the default: paper_stand names none
    assert s.model.name == "paper_biped"
    assert s.initial_q[1] == 0.95  # z_hip, the drop's height
    assert s.overrides == ["duration_s=0.02"]
    r = bipedsim.run(s)
    assert r.summary["overrides"] == ["duration_s=0.02"]
    assert r.summary["rows"] == 11
    with pytest.raises(ValueError, match="give set= to load_scenario"):
        bipedsim.run(s, set={"duration_s": 1})


def test_a_bad_key_raises_with_the_library_message():
    with pytest.raises(bipedsim.InputError, match="servos.gains.kq"):
        bipedsim.run(PAPER_STAND, set={"servos.gains.kq": 300})
    with pytest.raises(bipedsim.InputError, match="duration_s"):
        bipedsim.run(PAPER_STAND, set={"duration_s": "soon"})
    with pytest.raises(ValueError):  # InputError is a ValueError
        bipedsim.load_scenario(PAPER_STAND, set=["no equals sign"])


def test_a_bad_file_raises_naming_it(tmp_path):
    with pytest.raises(bipedsim.InputError, match="nowhere.yaml"):
        bipedsim.run(tmp_path / "nowhere.yaml")
    bad = tmp_path / "bad.yaml"
    bad.write_text(f"model: {PAPER_STAND.parent.parent / 'models' / 'paper_biped.yaml'}\n"
                   "duration_s: -1\n")
    with pytest.raises(bipedsim.InputError, match=r"bad.yaml:2:"):
        bipedsim.load_scenario(bad)


def test_a_diverged_run_returns_its_log_up_to_the_fault():
    # Gains 1e4 times the paper's with RK4: the servos' own stiffness is unstable (the
    # reliability test's fault); it blows up when the feet land.
    r = bipedsim.run(PAPER_STAND, set={"integrator": "{type: rk4, dt_s: 1e-4}",
                                       "servos.gains.kp": 2.41e6, "servos.gains.kd": 1.1e6,
                                       "duration_s": 0.5})
    s = r.summary
    assert s["completed"] is False and s["diverged"] is True
    assert "coordinate 'x_hip'" in s["message"]
    assert len(r.log["time_s"]) == s["rows"] >= 1
    assert r.log["time_s"][-1] == s["end_time_s"] < 0.5
    # The log keeps the states up to the last finite one (q ~ 1e76, qd ~ 1e159 there: its
    # kinetic energy overflows, as in the CLI's log.csv).
    model = bipedsim.load_model(PAPER_STAND.parent.parent / "models" / "paper_biped.yaml")
    for name in model.coordinate_names:
        assert np.isfinite(r.log[name]).all() and np.isfinite(r.log[name + "_rate"]).all(), name


INTERRUPTED_RUN = """
import signal, sys
import bipedsim
# Python's Ctrl-C handler, even where the test runner started us with SIGINT ignored.
signal.signal(signal.SIGINT, signal.default_int_handler)
try:
    bipedsim.run(sys.argv[1], out=sys.argv[2])
except KeyboardInterrupt:
    print("KeyboardInterrupt")
"""


def test_ctrl_c_stops_the_run_and_raises_keyboard_interrupt(tmp_path):
    walk = PAPER_STAND.parent / "paper_walk.yaml"  # seconds of work: time to interrupt it
    out = tmp_path / "walk"
    child = subprocess.Popen([sys.executable, "-c", INTERRUPTED_RUN, str(walk), str(out)],
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 60
    while not (out / "log.csv.partial").exists() and child.poll() is None:
        assert time.monotonic() < deadline
        time.sleep(0.01)
    child.send_signal(signal.SIGINT)
    stdout, stderr = child.communicate(timeout=60)
    assert child.returncode == 0, stderr
    assert stdout.strip() == "KeyboardInterrupt"
    # The files as `bipedsim run` leaves them on SIGINT: the log whole up to the stop.
    with open(out / "summary.json") as f:
        summary = json.load(f)
    assert summary["interrupted"] is True and summary["completed"] is False
    header, rows = read_log_csv(out / "log.csv")
    assert len(rows) == summary["rows"] < 7621
