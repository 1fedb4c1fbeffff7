"""Python says a run's warnings as the CLI prints them, and picks moments by what happens."""

import warnings

import pytest

import spinwing


def test_simulate_and_render_say_the_cli_warnings_as_spinwing_warnings(cli, tmp_path):
    # 3.5 V drives the calibrated robot's coil onto its stop: simulate prints it first, and
    # the Python calls say the same text as spinwing.SpinwingWarning (a UserWarning).
    out = tmp_path / "sim"
    printed = cli("simulate", "--set", "drive.voltage_v=3.5", "--duration", 0.4, "--out", out).stdout
    cli_warnings = [
        line.split("WARNING", 1)[1].strip()
        for line in printed.splitlines()
        if line.strip().startswith("WARNING")
    ]
    assert any("hits its stop" in w for w in cli_warnings), printed
    robot = spinwing.Robot(set={"drive.voltage_v": 3.5})
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        trace = robot.simulate(duration=0.4)
    said = [str(w.message) for w in caught if issubclass(w.category, spinwing.SpinwingWarning)]
    assert said == cli_warnings
    assert issubclass(spinwing.SpinwingWarning, UserWarning)
    # render of a run says the run's warnings (not the metrics window's).
    with pytest.warns(spinwing.SpinwingWarning, match="hits its stop"):
        spinwing.render(robot, at=0.3, width=64, height=48)
    # A moment named as --at names it: the second catch of the steady window.
    image = spinwing.render(robot, trace, at="catch:2", width=64, height=48)
    assert image.shape == (48, 64, 4)


def test_a_moment_the_run_lacks_is_a_value_error_saying_what_it_has():
    robot = spinwing.Robot(set={"simulation.duration_s": 0.2})
    with pytest.raises(ValueError, match="contact ratchet"):
        spinwing.render(robot, at="slip", width=64, height=48)
    with pytest.raises(ValueError, match="steady window"):
        spinwing.render(robot, at="catch:100000", width=64, height=48)
    with pytest.raises(ValueError, match="expected seconds or one of"):
        spinwing.render(robot, at="sometime", width=64, height=48)
