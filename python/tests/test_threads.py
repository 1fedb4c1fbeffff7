"""Long runs release the GIL (another Python thread keeps running) and stop on Ctrl-C."""

import os
import signal
import threading
import time

import pytest

import spinwing


def test_gil_released_during_rigid_run():
    robot = spinwing.Robot()
    result = {}

    def run():
        t0 = time.perf_counter()
        result["trace"] = robot.simulate(model="rigid", duration=2.0)
        result["wall"] = time.perf_counter() - t0

    worker = threading.Thread(target=run)
    ticks = []
    worker.start()
    while worker.is_alive():
        ticks.append(time.perf_counter())
    worker.join()
    assert len(result["trace"]) == 20001
    # The run takes ~0.6 s of CPU; this thread must have kept running throughout it: with the
    # GIL held it would not run at all until the run returned (one gap as long as the run).
    gaps = [b - a for a, b in zip(ticks, ticks[1:])]
    assert result["wall"] > 0.2
    assert len(ticks) > 1000, len(ticks)
    assert max(gaps) < 0.5 * result["wall"], (max(gaps), result["wall"])


def _interrupted_within(seconds, work):
    """Sends this process SIGINT (Ctrl-C) 0.3 s into `work`, which must then raise
    KeyboardInterrupt, all within `seconds`."""
    # Python's own Ctrl-C handler, whatever this process inherited: a shell's background job
    # (`cargo test &`) starts with SIGINT ignored, and Python then installs none.
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    timer = threading.Timer(0.3, lambda: os.kill(os.getpid(), signal.SIGINT))
    t0 = time.perf_counter()
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        work()
    elapsed = time.perf_counter() - t0
    timer.join()
    signal.signal(signal.SIGINT, previous)
    assert elapsed < seconds, elapsed


def test_ctrl_c_stops_a_long_run():
    robot = spinwing.Robot()
    # 60 s of rigid simulation is ~20 s of CPU: only an interrupt ends it this soon.
    _interrupted_within(3.0, lambda: robot.simulate(model="rigid", duration=60.0))


def test_ctrl_c_stops_a_parallel_sweep():
    """The sweep's points run on rayon's threads; Ctrl-C stops every one of them."""
    robot = spinwing.Robot()
    # 4 points of 30 s rigid runs: ~40 s of CPU on 2 cores.
    _interrupted_within(3.0, lambda: spinwing.sweep(
        robot, vary={"drive.voltage_v": [2.5, 2.7, 2.9, 3.1]}, model="rigid", duration=30.0))
