"""The README's Python example runs as pasted (matplotlib or not) and says what it shows."""

import pathlib
import re
import runpy

REPO = pathlib.Path(__file__).resolve().parents[2]


def test_readme_example_runs(tmp_path, monkeypatch, capsys):
    readme = (REPO / "README.md").read_text()
    section = readme.split("## From Python", 1)[1]
    code = re.search(r"```python\n(.*?)```", section, re.S).group(1)
    script = tmp_path / "example.py"
    script.write_text(code)
    monkeypatch.chdir(tmp_path)
    runpy.run_path(str(script), run_name="__main__")
    out = capsys.readouterr().out
    assert "995.0 µN·m/rad" in out  # the calibrated robot's k_coil (README "Calibration")
    assert "(720, 1280, 4) uint8" in out
    assert (tmp_path / "ratchet.png").stat().st_size > 10_000
    speeds = [float(x) for x in re.findall(r"V -> ([0-9.]+) rev/s", out)]
    assert len(speeds) == 7 and speeds == sorted(speeds)  # more voltage, faster (Fig. 6)
    f_wing = float(re.search(r"f_wing ([0-9.]+) rev/s", out).group(1))
    assert 40 < f_wing < 55  # the paper's ~47 rev/s


def test_readme_closed_loop_example_runs(tmp_path, monkeypatch, capsys):
    """The README's PI loop through spinwing.Simulation holds 40 rev/s as it says."""
    readme = (REPO / "README.md").read_text()
    section = readme.split("## The drive: waveforms", 1)[1]
    code = re.search(r"```python\n(.*?)```", section, re.S).group(1)
    script = tmp_path / "closed_loop.py"
    script.write_text(code)
    monkeypatch.chdir(tmp_path)
    runpy.run_path(str(script), run_name="__main__")
    out = capsys.readouterr().out
    held = re.search(r"held f_wing ([0-9.]+) rev/s at ([0-9.]+) V", out)
    assert held, out
    assert abs(float(held.group(1)) - 40.0) < 0.1
    assert 1.5 < float(held.group(2)) < 2.75  # less than the open-loop 2.75 V's 47.6 rev/s
    # The printed claim of the README is what the example prints.
    assert f"It prints `{out.splitlines()[0]}`" in readme


def test_readme_free_body_example_runs(tmp_path, monkeypatch, capsys):
    """The README's step-by-step free body prints the height it reached and its yaw rate."""
    readme = (REPO / "README.md").read_text()
    section = readme.split("### Step by step with a free body", 1)[1]
    code = re.search(r"```python\n(.*?)```", section, re.S).group(1)
    script = tmp_path / "free_body.py"
    script.write_text(code)
    monkeypatch.chdir(tmp_path)
    runpy.run_path(str(script), run_name="__main__")
    height, yaw_rate = (float(x) for x in capsys.readouterr().out.split())
    # 0.3 s after release the held robot is off the table (liftoff ≈ 0.21 s, README "Let go")
    # and yawing against the wings' drag.
    assert 0.5 < height < 100.0 and yaw_rate < 0.0
