"""The robot let go (flight.mode = "free", rigid model): the free body's channels from Python."""

import numpy as np
import pytest

import spinwing


def test_a_held_base_lifts_off_and_python_reads_its_flight():
    r = spinwing.Robot(
        "calibrated",
        set={
            "flight.mode": "free",
            "flight.base_yaw_inertia_mg_mm2": 1e7,
            "simulation.duration_s": 0.3,
        },
    )
    t = r.simulate(model="rigid")
    f = t.flight
    assert f is not None and len(f["height_mm"]) == len(t)
    assert f["height_mm"][-1] > 1.0 and np.all(f["weight_mn"] == f["weight_mn"][0])
    m = t.metrics()["flight"]
    assert m["liftoff_s"] is not None and 0.05 < m["liftoff_s"] < 0.3
    clamped = spinwing.Robot("calibrated", set={"simulation.duration_s": 0.01}).simulate(
        model="rigid"
    )
    assert clamped.flight is None and "flight" not in clamped.metrics()


def test_the_reduced_model_refuses_a_free_body():
    r = spinwing.Robot("calibrated", set={"flight.mode": "free", "simulation.duration_s": 0.01})
    with pytest.raises(ValueError, match="flight.mode"):
        r.simulate()


def test_the_step_api_reads_the_free_body():
    r = spinwing.Robot(
        "calibrated",
        set={
            "flight.mode": "free",
            "flight.base_yaw_inertia_mg_mm2": 1e7,
            "simulation.duration_s": 0.3,
        },
    )
    sim = spinwing.Simulation(r, model="rigid")
    heights = []
    for k in range(1, 31):
        sim.advance_to(0.01 * k)
        f = sim.flight()
        assert f is not None and set(f) >= {"height_mm", "yaw_rate_rev_s", "lift_mn"}
        heights.append(f["height_mm"])
    # On the table until the lift passes the weight (≈ 0.21 s), then rising.
    assert abs(heights[0]) < 1e-6 and heights[-1] > 1.0
    # The last step boundary is within one 11 µs step of the trace's last sample.
    assert abs(sim.trace.flight["height_mm"][-1] - heights[-1]) < 0.01
    clamped = spinwing.Simulation(spinwing.Robot("calibrated", set={"simulation.duration_s": 0.01}))
    assert clamped.flight() is None


def test_the_flight_camera_and_the_gltf_reach_python(tmp_path):
    r = spinwing.Robot(
        "calibrated",
        set={
            "flight.mode": "free",
            "flight.base_yaw_inertia_mg_mm2": 1e7,
            "simulation.duration_s": 0.4,
        },
    )
    t = r.simulate(model="rigid")
    img = spinwing.render(r, trace=t, at=0.4, camera="flight", width=320, height=180)
    assert img.shape == (180, 320, 4) and img[..., :3].std() > 5
    glb = spinwing.export(r, tmp_path / "flight.glb", model="rigid", from_=0.3, to=0.4, slowmo=1)
    assert b"free body" in glb.read_bytes()


def test_hover_holds_the_held_robot_as_the_cli_does():
    r = spinwing.Robot("calibrated", set={"flight.base_yaw_inertia_mg_mm2": 1e7})
    h = spinwing.hover(r, duration=4.0)
    s = h["summary"]
    assert s["liftoff_s"] is not None and s["settle_s"] is not None
    assert abs(s["final_height_mm"] - s["target_height_mm"]) < 1.0
    assert len(h["t_s"]) == len(h["height_mm"]) > 100
    assert h["trace"].flight is not None  # the free body's flight.csv, set by hover itself
    with pytest.raises(ValueError, match="hover.natural_frequency_hz"):
        spinwing.Robot("calibrated", set={"hover.natural_frequency_hz": float("nan")})
