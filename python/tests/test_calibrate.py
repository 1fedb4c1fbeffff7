"""`spinwing.calibrate` and `spinwing.paper` are the CLI's `calibrate` and `paper`: the same
fitted values and rows, the fitted robot usable at once, and a target out of reach refused as
the CLI refuses it."""

import re

import pytest

import spinwing


def test_calibrate_equals_cli(cli, tmp_path):
    p = cli("calibrate", "--duration", 1, "--fit", "titanium_spring.stiffness=900:1000",
            "--target", "f_wing_rev_s=47.0", "--grid", 5, "--out", tmp_path / "fit.toml")
    cli_value = float(re.search(r"titanium_spring\.stiffness = ([0-9.e+-]+)", p.stdout).group(1))

    robot = spinwing.Robot(set={"simulation.duration_s": 1})
    result = spinwing.calibrate(robot, fit={"k_coil": (900, 1000)},
                                target={"f_wing_rev_s": 47.0}, grid=5, out=tmp_path / "py.toml")
    # The fitted robot file: the CLI's bytes, and the text returned.
    assert (tmp_path / "py.toml").read_bytes() == (tmp_path / "fit.toml").read_bytes()
    assert result["text"] == (tmp_path / "py.toml").read_text()
    value, stderr = result["params"]["titanium_spring.stiffness"]
    assert value == cli_value and stderr is None  # one target, one key: no uncertainty
    assert result["targets"]["f_wing_rev_s"][0] == 47.0
    assert abs(result["targets"]["f_wing_rev_s"][1] - 47.0) < 47.0 * 1e-3
    assert result["evaluations"] > 5 and result["cost"] >= 0
    fitted = result["robot"]
    assert fitted["titanium_spring.stiffness"] == value
    assert fitted.simulate().metrics() == result["metrics"]


def test_calibrate_refuses_what_it_cannot_reach(tmp_path):
    robot = spinwing.Robot(set={"simulation.duration_s": 0.5})
    with pytest.raises(ValueError, match="did not reach its targets within tolerance"):
        spinwing.calibrate(robot, fit={"drive.voltage_v": (2.7, 2.8)},
                           target={"f_wing_rev_s": 80.0}, grid=3, out=tmp_path / "no.toml")
    assert not (tmp_path / "no.toml").exists()
    with pytest.raises(ValueError, match="no metric `f_wing`"):
        spinwing.calibrate(robot, fit={"drive.voltage_v": (2.7, 2.8)}, target={"f_wing": 47})
    with pytest.raises(ValueError, match="lo < hi"):
        spinwing.calibrate(robot, fit={"drive.voltage_v": (3, 2)}, target={"f_wing_rev_s": 47})
    with pytest.raises(ValueError, match=r"fit drive\.voltage_v: expected \(lo, hi\) bounds"):
        spinwing.calibrate(robot, fit={"drive.voltage_v": 2.7}, target={"f_wing_rev_s": 47})
    with pytest.raises(ValueError, match="target f_wing_rev_s: expected a number"):
        spinwing.calibrate(robot, fit={"drive.voltage_v": (2.7, 2.8)},
                           target={"f_wing_rev_s": "fast"})
    with pytest.raises(ValueError, match="grid 1: expected at least 2"):
        spinwing.calibrate(robot, fit={"k_coil": (900, 1000)}, target={"f_wing_rev_s": 47},
                           grid=1)
    with pytest.raises(ValueError, match="tolerance 0: expected a relative tolerance > 0"):
        spinwing.calibrate(robot, fit={"k_coil": (900, 1000)}, target={"f_wing_rev_s": 47},
                           tolerance=0)


def test_paper_equals_cli(cli, tmp_path):
    """`spinwing.paper()` is paper.json, row for row, with `set` as `--set`."""
    import json

    # Without the mechanism's rows (a minute's contact run each way); they are built by the
    # same library call either way.
    cli("paper", "--set", "drive.voltage_v=2.8", "--no-mechanism", "--out", tmp_path)
    rows = json.loads((tmp_path / "paper.json").read_text())
    assert spinwing.paper(set={"drive.voltage_v": 2.8}, mechanism=False) == rows
    assert len(rows) > 30 and {"quantity", "paper", "spinwing", "verdict"} <= set(rows[0])
    with pytest.raises(ValueError, match="drive.voltag"):
        spinwing.paper(set={"drive.voltag": 2.8})


def test_compare_equals_cli(cli, tmp_path):
    """`spinwing.compare` gives compare.csv's rows (the same doubles), compare.md's text and
    the two traces the CLI writes."""
    out = tmp_path / "cli"
    cli("compare", "--duration", 0.2, "--out", out)
    lines = [l for l in (out / "compare.csv").read_text().splitlines() if not l.startswith("#")]
    assert lines[0] == "metric,reduced,rigid,difference,relative"
    result = spinwing.compare(spinwing.Robot(), duration=0.2)
    assert len(result["rows"]) == len(lines) - 1
    for row, line in zip(result["rows"], lines[1:]):
        metric, reduced, rigid, difference, relative = line.split(",")
        assert row["metric"] == metric
        for key, text in [
            ("reduced", reduced),
            ("rigid", rigid),
            ("difference", difference),
            ("relative", relative),
        ]:
            assert row[key] == (float(text) if text else None), metric
    assert result["markdown"] == (out / "compare.md").read_text()
    assert result["rigid"].model == "rigid" and result["reduced"].model == "reduced"
    for model in ("reduced", "rigid"):
        csv = result[model].to_csv(tmp_path / f"{model}.csv")
        assert csv.read_bytes() == (out / model / "trace.csv").read_bytes()


def test_compare_of_the_mechanism_has_its_third_run(cli, tmp_path):
    """A mechanism robot's comparison carries the third run the CLI makes (the rigid model on
    the compliant-pawl law beside the contact ratchet), as compare.csv's `third*` columns."""
    out = tmp_path / "cli"
    cli("compare", "--robot", "mechanism", "--duration", 0.05, "--out", out)
    lines = [l for l in (out / "compare.csv").read_text().splitlines() if not l.startswith("#")]
    assert lines[0].endswith(",third,third_difference,third_relative")
    result = spinwing.compare(spinwing.Robot("mechanism"), duration=0.05)
    assert result["third"].model == "rigid"
    for row, line in zip(result["rows"], lines[1:]):
        cells = line.split(",")
        assert row["metric"] == cells[0]
        assert row["third"] == (float(cells[5]) if cells[5] else None), cells[0]
        assert row["third_difference"] == (float(cells[6]) if cells[6] else None), cells[0]
    assert result["markdown"] == (out / "compare.md").read_text()
