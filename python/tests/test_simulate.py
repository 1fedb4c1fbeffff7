"""A Python simulate is the CLI's: trace.csv and metrics.json byte for byte, channels as the
CSV's values, for presets, overrides, a robot file on disk and both models."""

import json

import numpy as np
import pytest

import spinwing


def _cli_run(cli, tmp_path, *args):
    out = tmp_path / "cli"
    cli("simulate", *args, "--out", out)
    return (out / "trace.csv").read_bytes(), (out / "metrics.json").read_bytes()


@pytest.mark.parametrize(
    "robot, set_, model, duration, ratchet",
    [
        ("calibrated", {"drive.voltage_v": 2.5}, "reduced", 0.5, None),
        ("printed", {}, "reduced", 0.3, None),
        ("calibrated", {"k_con": 180, "drive.frequency_hz": 505.0}, "rigid", 0.2, "toothed"),
    ],
)
def test_simulate_equals_cli_bytes(cli, tmp_path, robot, set_, model, duration, ratchet):
    r = spinwing.Robot(robot, set=set_)
    args = ["--robot", robot, "--model", model]
    for k, v in set_.items():
        args += ["--set", f"{k}={v:g}" if isinstance(v, float) else f"{k}={v}"]
    if ratchet:
        args += ["--set", f"ratchet.kind={ratchet}"]
    args += ["--duration", duration]
    csv, metrics = _cli_run(cli, tmp_path, *args)

    trace = r.simulate(model=model, duration=duration, ratchet=ratchet)
    path = trace.to_csv(tmp_path / "py-trace.csv")
    assert path.read_bytes() == csv
    assert trace.metrics_json().encode() == metrics
    assert trace.metrics() == json.loads(metrics)
    trace_csv, metrics_json = trace.save(tmp_path / "py")
    assert trace_csv.read_bytes() == csv and metrics_json.read_bytes() == metrics


@pytest.mark.parametrize(
    "args, kwargs, rows",
    [
        ([], {}, 2001),
        # A contact-ratchet run: its mechanism and per-beam columns are channels too.
        (["--model", "rigid", "--set", "ratchet.kind=contact"],
         {"model": "rigid", "ratchet": "contact"}, 101),
    ],
)
def test_channels_are_the_csv_columns(cli, tmp_path, args, kwargs, rows):
    """Each channel rounds to the CSV's float32 value; time_s is t_ms in seconds."""
    duration = 0.2 if rows == 2001 else 0.01
    csv, _ = _cli_run(cli, tmp_path, *args, "--duration", duration)
    lines = csv.decode().splitlines()
    header = lines[0].split(",")
    table = np.array([[np.float32(x) for x in line.split(",")] for line in lines[1:]])
    trace = spinwing.Robot().simulate(duration=duration, **kwargs)
    assert list(trace.channels) == header
    assert len(trace) == table.shape[0] == rows
    for i, name in enumerate(header):
        assert name in trace
        column = trace[name]
        assert column.dtype == np.float64 and column.shape == (len(trace),)
        np.testing.assert_array_equal(column.astype(np.float32), table[:, i], err_msg=name)
    np.testing.assert_array_equal(trace.time_s, trace["t_ms"] / 1000.0)
    assert trace.channels["f_wing_rev_s"] == "rev/s"
    if kwargs:
        assert trace.channels["beam0_force_mn"] == "mN"
        assert trace.channels["max_overlap_mm"] == "mm"
        assert trace.channels["beam9_contact"] == ""
        assert "beam10_contact" not in trace
        # Beams touch and carry load within the first 10 ms.
        assert trace["beam0_contact"].max() == 1.0 and trace["beam0_force_mn"].max() > 0.1
    else:
        assert "beam0_force_mn" not in trace
    assert trace.channels["drag_torque_unm"] == "µN·m"


def test_robot_file_on_disk_and_keys(cli, tmp_path):
    """A robot written by to_toml() loads back (Python and CLI) as the same robot."""
    r = spinwing.Robot("calibrated", set={"drive.voltage_v": 3})
    assert r["drive.voltage_v"] == 3.0
    assert r["titanium_spring.stiffness"] == 995.0  # the calibrated robot (README)
    assert r["k_coil"] == r["titanium_spring.stiffness"]  # the paper's symbol
    assert isinstance(r["drive"], dict) and r["drive"]["voltage_v"] == 3.0
    assert "drive.voltage_v" in r.keys() and "drive.voltage_v" in r
    path = tmp_path / "robot.toml"
    path.write_text(r.to_toml())
    from_disk = spinwing.Robot(str(path))
    assert from_disk["drive.voltage_v"] == 3.0
    csv, metrics = _cli_run(cli, tmp_path, "--robot", path, "--duration", 0.2)
    trace = from_disk.simulate(duration=0.2)
    assert trace.to_csv(tmp_path / "t.csv").read_bytes() == csv
    assert trace.metrics_json().encode() == metrics


def test_overrides_accumulate_like_repeated_set(cli, tmp_path):
    base = spinwing.Robot("calibrated", set={"drive.voltage_v": 2.5})
    more = base.with_set({"k_con": 170})
    assert more.overrides == ["drive.voltage_v=2.5", "k_con=170"]
    csv, metrics = _cli_run(
        cli, tmp_path, "--set", "drive.voltage_v=2.5", "--set", "k_con=170", "--duration", 0.2
    )
    trace = more.simulate(duration=0.2)
    assert trace.to_csv(tmp_path / "t.csv").read_bytes() == csv
    assert trace.metrics_json().encode() == metrics
