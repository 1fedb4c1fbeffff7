"""What simulate costs through Python against the library call (run: python simulate_overhead.py).

Both run in this process on the same robot: the library's Robot::simulate timed in Rust
(spinwing._spinwing.library_simulate_seconds, no Python in the loop), and Robot.simulate from
Python (argument checks, the signal checks that let Ctrl-C in, the Trace object). Reports the
fastest and the median run of each (in alternating blocks) and the differences; the target is
within 5 %. Converting channels to numpy is timed apart (it is not part of simulate).

Measured on the 2-core development machine (load ≈ 5 from other builds), two runs of
`python simulate_overhead.py 20`: reduced 2 s, fastest +0.25 % and −0.15 % (6.06 against
6.05 ms), median +0.01 % and +0.11 %; rigid 0.5 s, median +1.6 % and +0.5 % (fastest ±20 %: the
machine's swings). A 0.1 ms run costs 2.1 µs through Python against 1.4 µs. (Running each
simulation on a thread of its own, as sweeps and renders do, cost +40 % at the median: the new
thread's malloc arena pays page faults for the trace's memory; simulate runs on the calling thread
for that reason, python/src/interrupt.rs.)
"""

import statistics
import sys
import time

import spinwing
from spinwing import _spinwing


def python_seconds(robot, model, runs):
    out = []
    for _ in range(runs):
        t0 = time.perf_counter()
        robot.simulate(model=model)
        out.append(time.perf_counter() - t0)
    return out


def main():
    runs = int(sys.argv[1]) if len(sys.argv) > 1 else 30
    for model, duration, n in [("reduced", 2.0, 10 * runs), ("rigid", 0.5, runs)]:
        robot = spinwing.Robot("calibrated", set={"simulation.duration_s": duration})
        robot.simulate(model=model)  # warm caches and the allocator
        # Blocks of runs, the two alternating, so that drift of the machine's speed hits both
        # alike while each block runs in the allocator's steady state.
        lib, py = [], []
        block = max(1, n // 10)
        for _ in range(10):
            lib += _spinwing.library_simulate_seconds(robot, model, block)
            py += python_seconds(robot, model, block)
        for what, f in [("fastest", min), ("median", statistics.median)]:
            ml, mp = f(lib), f(py)
            print(
                f"{model:8s} {duration} s, {what} of {n}: library {ml * 1e3:8.3f} ms, "
                f"through Python {mp * 1e3:8.3f} ms, overhead {100 * (mp - ml) / ml:+.2f} %"
            )
    trace = spinwing.Robot().simulate()
    t0 = time.perf_counter()
    for name in trace.channels:
        trace[name]
    print(f"all {len(trace.channels)} channels of a 2 s trace as numpy: "
          f"{(time.perf_counter() - t0) * 1e3:.3f} ms")


if __name__ == "__main__":
    main()
