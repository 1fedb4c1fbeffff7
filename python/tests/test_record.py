"""`--record run.rrd` read back with the Rerun SDK: the entities, the timeline and the values are
trace.csv's and events.csv's."""

import csv

import numpy as np
import pytest

import pyarrow as pa  # rerun-sdk's dependency
import rerun.experimental as rrx  # rerun-sdk==0.36.3, as tests/python.rs installs it

import spinwing


def read_rrd(path):
    """Per entity path: (sim_time in ns, rows of the entity's one component) and whether static."""
    store = rrx.RrdReader(path).store()
    out = {}
    for chunk in store.stream().to_chunks():
        rb = chunk.to_record_batch()
        entity = str(chunk.entity_path)
        comps = [n for n in rb.schema.names if ":" in n]
        entry = out.setdefault(entity, {"static": chunk.is_static, "t": [], "cols": {}})
        if "sim_time" in rb.schema.names:
            entry["t"].extend(rb.column("sim_time").cast(pa.int64()).to_pylist())
        for name in comps:
            entry["cols"].setdefault(name, []).extend(rb.column(name).to_pylist())
    return out


def read_csv(path):
    with open(path) as f:
        rows = [r for r in csv.reader(line for line in f if not line.startswith("#"))]
    return rows[0], rows[1:]


def test_a_contact_run_recorded_reads_back_as_its_trace_and_events(cli, tmp_path):
    out, rrd = tmp_path / "sim", tmp_path / "run.rrd"
    printed = cli(
        "simulate", "--robot", "mechanism", "--model", "rigid", "--duration", 0.02,
        "--record", rrd, "--out", out,
    ).stdout
    assert "Rerun recording" in printed and rrd.exists(), printed
    rec = read_rrd(rrd)
    for entity in ["/robot/wings", "/robot/coil_rotor_ring", "/robot/shaft", "/robot/shaft/beam_0",
                   "/robot/tip_forces", "/trace/theta_coil_deg", "/trace/beam0_force_mn",
                   "/events"]:
        assert entity in rec, sorted(rec)
    assert any("Mesh3D:vertex_positions" in c for c in rec["/robot/wings"]["cols"])
    header, rows = read_csv(out / "trace.csv")
    t_ms = np.array([float(r[0]) for r in rows])
    for column in ["theta_coil_deg", "f_wing_rev_s", "beam0_force_mn", "tunnelling_events"]:
        j = header.index(column)
        entry = rec[f"/trace/{column}"]
        times = np.array(entry["t"], dtype=np.int64)
        values = np.array([v[0] for v in entry["cols"]["Scalars:scalars"]])
        order = np.argsort(times)
        # Every sample, on the sim_time timeline (ns), the CSV's values (f32 text).
        np.testing.assert_array_equal(times[order], np.round(t_ms * 1e6).astype(np.int64))
        np.testing.assert_allclose(values[order], [float(r[j]) for r in rows],
                                   rtol=2e-6, atol=1e-6)
    # The events, each a log line at its time.
    _, events = read_csv(out / "events.csv")
    logged = rec["/events"]
    assert len(logged["cols"]["TextLog:text"]) == len(events) > 0
    first = min(logged["t"])
    assert first == round(float(events[0][0]) * 1e6)
    # The shaft turns over time: its transform is logged at every sample.
    shaft = rec["/robot/shaft"]
    assert len(shaft["t"]) == len(rows)


def test_recording_bad_paths_and_bounds_are_bad_input(cli, tmp_path):
    (tmp_path / "afile").write_text("not a folder")
    for args, says in [
        (["--record", tmp_path / "run.txt"], ".rrd"),
        (["--record", tmp_path / "afile" / "x.rrd"], "--record"),
        (["--record", tmp_path / "x.rrd", "--record-every", 0], "--record-every 0"),
        (["--duration", 5, "--record", tmp_path / "x.rrd", "--record-every", 1], "40000"),
    ]:
        p = cli("simulate", *args, "--out", tmp_path / "o", check=False)
        assert p.returncode == 2, p.stderr
        assert says in p.stderr, p.stderr
        assert not (tmp_path / "o").exists() and not (tmp_path / "x.rrd").exists()


def test_python_records_a_trace(tmp_path):
    trace = spinwing.Robot(set={"simulation.duration_s": 0.05}).simulate()
    path = trace.record(tmp_path / "py.rrd")
    rec = read_rrd(path)
    assert "/trace/theta_coil_deg" in rec and "/robot/wings" in rec
    assert len(rec["/trace/theta_coil_deg"]["t"]) == len(trace)
    with pytest.raises(ValueError, match="rrd"):
        trace.record(tmp_path / "py.txt")
