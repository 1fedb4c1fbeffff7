"""Bad input raises ValueError (KeyError for a missing key or channel) naming what is wrong, in
the CLI's words; nothing panics across the boundary."""

import numpy as np
import pytest

import spinwing


def _cli_error(cli, *args):
    p = cli(*args, check=False)
    assert p.returncode == 2, p.stderr
    return p.stderr.strip().removeprefix("error: ")


def test_misspelt_key_names_it_and_the_nearest(cli):
    with pytest.raises(ValueError) as e:
        spinwing.Robot("calibrated", set={"drive.voltag_v": 2})
    message = str(e.value)
    assert "drive.voltag_v" in message and "drive.voltage_v" in message
    cli_message = _cli_error(cli, "simulate", "--set", "drive.voltag_v=2", "--out", "/tmp/x")
    assert message == cli_message.replace("--set ", "set ", 1)


def test_out_of_range_value_is_the_cli_message(cli):
    with pytest.raises(ValueError) as e:
        spinwing.Robot(set={"drive.voltage_v": -5})
    assert "drive.voltage_v" in str(e.value) and "out of range" in str(e.value)
    cli_message = _cli_error(cli, "simulate", "--set", "drive.voltage_v=-5", "--out", "/tmp/x")
    assert str(e.value) == cli_message


def test_missing_robot_file():
    with pytest.raises(ValueError, match="no-such-robot.toml"):
        spinwing.Robot("no-such-robot.toml")


def test_bad_arguments_name_themselves():
    robot = spinwing.Robot()
    with pytest.raises(ValueError, match="rigi"):
        robot.simulate(model="rigi")
    with pytest.raises(ValueError, match="duration"):
        robot.simulate(duration=-1.0)
    with pytest.raises(ValueError, match="duration"):
        robot.simulate(duration=float("nan"))
    with pytest.raises(ValueError, match="ratchet.kind"):
        robot.simulate(ratchet="sprocket")
    with pytest.raises(ValueError, match="set drive.voltage_v"):
        spinwing.Robot(set={"drive.voltage_v": [1, 2]})
    with pytest.raises(ValueError, match="camera `nope`"):
        spinwing.render(robot, at=0.01, camera="nope")
    with pytest.raises(ValueError, match="width"):
        spinwing.render(robot, at=0.01, width=4)
    with pytest.raises(ValueError, match="at"):
        spinwing.render(robot, at=-1.0)
    with pytest.raises(ValueError, match="drive.voltag_v"):
        spinwing.sweep(robot, vary={"drive.voltag_v": [1.0, 2.0]}, duration=0.1)
    with pytest.raises(ValueError, match="drive.voltage_v"):
        spinwing.sweep(robot, vary={"drive.voltage_v": []})
    with pytest.raises(ValueError, match="fps"):
        spinwing.video(robot, "/tmp/never.gif", fps=1000.0)
    with pytest.raises(KeyError, match="drive.voltage_v"):
        robot["drive.voltag_v"]
    trace = robot.simulate(duration=0.05)
    with pytest.raises(KeyError, match="f_wing_rev_s"):
        trace["f_wing_revs"]
    with pytest.raises(ValueError, match="RGBA"):
        spinwing.save_png(np.zeros((16, 16, 3), dtype=np.uint8), "/tmp/never.png")


def test_unwritable_output_is_oserror(tmp_path):
    trace = spinwing.Robot().simulate(duration=0.05)
    blocker = tmp_path / "file"
    blocker.write_text("")
    with pytest.raises(OSError):
        trace.to_csv(blocker / "trace.csv")


def test_divergence_is_runtime_error_in_the_cli_words(cli):
    """A value inside its range that drives the model to NaN/∞ (a 1e-300 Ω coil: the current
    overflows) raises RuntimeError naming the key, as the CLI's message does."""
    robot = spinwing.Robot(set={"coil.resistance_ohm": "1e-300"})
    for model in ["reduced", "rigid"]:
        with pytest.raises(RuntimeError) as e:
            robot.simulate(model=model, duration=0.02)
        assert "non-finite" in str(e.value) and "coil.resistance_ohm = 1e-300" in str(e.value)
        cli_message = _cli_error(cli, "simulate", "--model", model, "--set",
                                 "coil.resistance_ohm=1e-300", "--duration", 0.02,
                                 "--out", "/tmp/never")
        assert str(e.value) == cli_message


def test_failed_sweep_point_is_a_nan_row(cli, tmp_path):
    table = spinwing.sweep(spinwing.Robot(), vary={"coil.resistance_ohm": [108.0, 1e-300]},
                           duration=0.05, csv=tmp_path / "py.csv")
    cli("sweep", "--vary", "coil.resistance_ohm=108,1e-300", "--duration", 0.05,
        "--out", tmp_path / "cli")
    assert (tmp_path / "py.csv").read_bytes() == (tmp_path / "cli" / "sweep.csv").read_bytes()
    assert table["status"][0] == "ok" and "non-finite" in table["status"][1]
    assert np.isfinite(table["f_wing_rev_s"][0]) and np.isnan(table["f_wing_rev_s"][1])
    with pytest.raises(ValueError, match="every point of the sweep failed"):
        spinwing.sweep(spinwing.Robot(), vary={"coil.resistance_ohm": [1e-300]}, duration=0.05)


def test_derived_run_lengths_name_their_arguments():
    """A still's run (1 ms past `at`, half its exposure more) past the 600 s limit names `at`
    and `exposure_us`, not `simulation.duration_s`."""
    with pytest.raises(ValueError, match=r"at 599\.99 and exposure_us 100000: .*600\.041 s"):
        spinwing.render(spinwing.Robot(), at=599.99, exposure_us=100000, width=64, height=64)


def test_a_still_past_its_trace_is_refused():
    """Drawing a trace at an instant (or an exposure) it does not reach is an error naming both,
    not the trace's last pose."""
    robot = spinwing.Robot()
    trace = robot.simulate(duration=0.05)
    with pytest.raises(ValueError, match=r"at 0\.2: the trace covers 0 to 0\.05 s"):
        spinwing.render(robot, trace, at=0.2, width=64, height=64)
    with pytest.raises(ValueError, match=r"at 0\.0495 with exposure_us 2000"):
        spinwing.render(robot, trace, at=0.0495, exposure_us=2000, width=64, height=64)


def test_out_of_range_ints_and_non_finite_values_name_their_argument(tmp_path):
    """A NaN is refused by the key's range, as the CLI's `--set key=NaN`; an int too large or
    negative for its argument, or an array of the wrong kind, is a ValueError naming it, not
    PyO3's conversion error."""
    with pytest.raises(ValueError, match=r"drive.voltage_v` = NaN is out of range.*finite"):
        spinwing.Robot(set={"drive.voltage_v": float("nan")})
    with pytest.raises(ValueError, match="coil.turns_axial.*64-bit"):
        spinwing.Robot(set={"coil.turns_axial": 10**30})
    robot = spinwing.Robot()
    for width in (-1, 2**40, 10**30):
        with pytest.raises(ValueError, match=f"width {width if width < 2**63 else ''}"):
            spinwing.render(robot, at=0.01, width=width, height=64)
    with pytest.raises(ValueError, match="height -5"):
        spinwing.video(robot, tmp_path / "v.gif", height=-5)
    # The video's own checks name this function's arguments, not the CLI's flags.
    for kwargs, needle in [
        ({"strobe": float("nan")}, "strobe: the phase"),
        ({"from_": 0.2, "to": 0.1}, "from_/to: need"),
        ({"fps": 1e9}, "fps 1e9"),
    ]:
        with pytest.raises(ValueError, match=needle) as e:
            spinwing.video(robot, tmp_path / "v.gif", **kwargs)
        assert "--" not in str(e.value), str(e.value)
    with pytest.raises(TypeError, match="int"):
        spinwing.render(robot, at=0.01, width=64.0, height=64)
    with pytest.raises(ValueError, match="grid -1"):
        spinwing.calibrate(robot, fit={"drive.voltage_v": (1, 3)}, target={"f_wing_rev_s": 47}, grid=-1)
    for image, needle in [
        (np.zeros((16, 16, 4), dtype=np.float32), "float32"),
        (np.zeros((16, 16), dtype=np.uint8), r"\(16, 16\)"),
        (np.zeros((0, 16, 4), dtype=np.uint8), "at least one pixel"),
    ]:
        with pytest.raises(ValueError, match=needle):
            spinwing.save_png(image, tmp_path / "never.png")
    assert not (tmp_path / "never.png").exists()
