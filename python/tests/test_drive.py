"""The drive from Python: waveforms through set=, the resonance search and the closed loop equal
to the CLI's files, and keys as dicts."""

import numpy as np
import pytest

import spinwing


def test_a_waveform_is_a_key_like_any_other(cli, tmp_path):
    set_ = {"drive.waveform": "pwm", "drive.duty": 0.7, "simulation.duration_s": 0.4}
    trace = spinwing.Robot("calibrated", set=set_).simulate()
    out = tmp_path / "cli"
    cli("simulate", "--set", "drive.waveform=pwm", "--set", "drive.duty=0.7",
        "--set", "simulation.duration_s=0.4", "--out", out)
    assert trace.to_csv(tmp_path / "py.csv").read_bytes() == (out / "trace.csv").read_bytes()
    v = trace["v_s_v"]
    assert set(np.unique(v)) == {-2.75, 0.0, 2.75}  # a three-level PWM
    with pytest.raises(ValueError, match="drive.duty"):
        spinwing.Robot("calibrated", set={"drive.waveform": "pwm", "drive.duty": 1.5})


def test_resonance_is_the_cli_s(cli, tmp_path):
    robot = spinwing.Robot("calibrated", set={"simulation.duration_s": 1.2})
    found = spinwing.resonance(robot, from_=500, to=510, step=2, csv=tmp_path / "py.csv")
    out = tmp_path / "cli"
    cli("resonance", "--set", "simulation.duration_s=1.2", "--from", 500, "--to", 510,
        "--step", 2, "--out", out)
    assert (tmp_path / "py.csv").read_bytes() == (out / "resonance.csv").read_bytes()
    assert list(found["drive_hz"]) == [500, 502, 504, 506, 508, 510]
    assert abs(found["coil"]["drive_hz"] / 2 - 252.5) < 1.5 and not found["coil"]["at_edge"]
    assert found["summary"].startswith("loaded coil resonance")
    with pytest.raises(ValueError, match="step"):
        spinwing.resonance(robot, step=0)


def test_control_holds_its_target():
    robot = spinwing.Robot("calibrated", set={"control.target_f_wing_rev_s": 35.0})
    run = spinwing.control(robot, duration=0.8)
    s = run["summary"]
    assert abs(s["final_f_wing_rev_s"] - 35.0) < 0.2 and s["settle_s"] < 0.6
    assert run["voltage_v"].shape == run["t_s"].shape
    assert len(run["trace"]) == 8001
    with pytest.raises(ValueError, match="control.kp_v_per_rev_s"):
        spinwing.Robot("calibrated", set={"control.kp_v_per_rev_s": float("nan")})


def test_keys_are_dicts_as_the_cli_lists_them(cli):
    robot = spinwing.Robot("calibrated")
    rows = spinwing.keys(robot, "drive")
    names = [r["key"] for r in rows]
    assert "drive.waveform" in names and "drive.frequency_hz" in names
    freq = next(r for r in rows if r["key"] == "drive.frequency_hz")
    assert freq["unit"] == "Hz" and freq["aliases"] == ["f_drive"] and "§III" in freq["source"]
    text = cli("keys", "drive").stdout
    for r in rows:
        assert f"{r['key']} = {r['value']} [{r['unit']}]" in text
    with pytest.raises(ValueError, match="no robot-file key"):
        spinwing.keys(robot, "zzzz")


def test_plot_figures_are_the_cli_s(cli, tmp_path):
    """spinwing.plot: each figure as RGBA pixels, and with out= the CLI's files, byte for byte."""
    robot = spinwing.Robot("calibrated", set={"drive.waveform": "sine"})
    trace = robot.simulate(duration=0.3)
    out = tmp_path / "cli"
    cli("plot", "--set", "drive.waveform=sine", "--duration", 0.3, "--out", out)
    for figure, stem in [("fig5", "fig5-dynamics"), ("fig3", "fig3-back-emf"), ("drive", "drive")]:
        mine = tmp_path / figure
        image = spinwing.plot(trace, figure, out=mine)
        assert image.dtype == np.uint8 and image.shape[2] == 4 and (image[..., 3] == 255).all()
        for ext in ("png", "svg"):
            assert (mine / f"{stem}.{ext}").read_bytes() == (out / f"{stem}.{ext}").read_bytes()
    assert spinwing.plot(trace).shape == (1000, 1400, 4)
    with pytest.raises(ValueError, match="fig9"):
        spinwing.plot(trace, "fig9")


def test_scale_is_the_cli_s_and_its_robot_runs(cli, tmp_path):
    """spinwing.scale as `spinwing scale`: scale.md's text, and a scaled Robot that simulates,
    takes overrides and reads its keys like any other."""
    robot = spinwing.Robot("calibrated", set={"simulation.duration_s": 0.5})
    found = spinwing.scale(robot, 2.0, out=tmp_path / "py")
    out = tmp_path / "cli"
    cli("scale", "--set", "simulation.duration_s=0.5", "--mass-factor", 2, "--out", out)
    assert found["markdown"] == (out / "scale.md").read_text()
    for name in ("scale.md", "scaled-robot.toml"):
        assert (tmp_path / "py" / name).read_bytes() == (out / name).read_bytes(), name
    scaled = found["robot"]
    assert abs(scaled["structure.total_mass_mg"] - 2 * robot["structure.total_mass_mg"]) < 1e-9
    assert found["scaled"]["f_wing_rev_s"] == scaled.simulate().metrics()["f_wing_rev_s"]
    faster = scaled.with_set({"drive.voltage_v": 3.0}).simulate(duration=0.3)
    assert len(faster) == 3001
    assert any(k["key"] == "drive.voltage_v" for k in spinwing.keys(scaled, "voltage"))
    with pytest.raises(ValueError, match="mass_factor|mass-factor"):
        spinwing.scale(robot, -1.0)
