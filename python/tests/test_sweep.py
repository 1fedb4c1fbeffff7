"""A Python sweep is the CLI's: sweep.csv byte for byte, and its columns as numpy arrays."""

import csv
import io

import numpy as np

import spinwing


def _cli_csv(cli, tmp_path, *args):
    out = tmp_path / "cli"
    cli("sweep", *args, "--out", out)
    return (out / "sweep.csv").read_bytes()


def test_sweep_equals_cli_csv(cli, tmp_path):
    expected = _cli_csv(cli, tmp_path, "--vary", "drive.voltage_v=2:3.5:4", "--duration", 0.3)
    robot = spinwing.Robot("calibrated")
    table = spinwing.sweep(robot, vary={"drive.voltage_v": np.linspace(2, 3.5, 4)},
                           duration=0.3, csv=tmp_path / "py.csv")
    assert (tmp_path / "py.csv").read_bytes() == expected

    rows = list(csv.DictReader(io.StringIO(
        "\n".join(l for l in expected.decode().splitlines() if not l.startswith("#")))))
    assert len(rows) == 4
    np.testing.assert_array_equal(table["index"], [0, 1, 2, 3])
    np.testing.assert_array_equal(table["drive.voltage_v"], [2.0, 2.5, 3.0, 3.5])
    for name in ["f_wing_rev_s", "lift_mg", "ledger.e_in_uj", "p_net_mw"]:
        assert table[name].dtype == np.float64
        np.testing.assert_array_equal(table[name], [float(r[name]) for r in rows])
    assert table["phase_locked"].dtype == bool
    assert list(table["status"]) == ["ok"] * 4
    # More voltage, more speed (the paper's Fig. 6 trend): the columns are in grid order.
    assert np.all(np.diff(table["f_wing_rev_s"]) > 0)
    # Every column of the CSV is there.
    assert list(table) == list(rows[0])


def test_two_key_grid_and_symbols(cli, tmp_path):
    expected = _cli_csv(cli, tmp_path, "--vary", "drive.voltage_v=2,3", "--vary",
                        "k_con=150,200", "--duration", 0.2)
    table = spinwing.sweep(spinwing.Robot(), vary={"drive.voltage_v": [2.0, 3.0],
                                                   "k_con": [150, 200]},
                           duration=0.2, csv=tmp_path / "py.csv")
    assert (tmp_path / "py.csv").read_bytes() == expected
    np.testing.assert_array_equal(table["steel_spring.stiffness"], [150, 200, 150, 200])
    np.testing.assert_array_equal(table["drive.voltage_v"], [2, 2, 3, 3])
