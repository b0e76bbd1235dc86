#!/usr/bin/python3
"""Forward kinematics of 1e6 poses from Python: scarasim.Robot.fk (one C++ loop over the array)
against numpy code written the way the source document writes FK (x = L1 cos t1 + L2 cos(t1 + t2),
y = L1 sin t1 + L2 sin(t1 + t2), vectorised over arrays), and against the per-pose Python loop of the
source's scripts (math.cos, math.sin one pose at a time).

Usage: PYTHONPATH=build/python bench/bench_python_fk.py [--poses N] [--repeats R] [--no-loop]
Prints one JSON object: the median and minimum wall time and the median CPU time of each [ms], and the
largest difference between scarasim's and numpy's tips [m]."""
import argparse
import json
import math
import statistics
import time

import numpy as np

import scarasim


def numpy_fk(L1, L2, q):
    t1, t2 = q[:, 0], q[:, 1]
    x = L1 * np.cos(t1) + L2 * np.cos(t1 + t2)
    y = L1 * np.sin(t1) + L2 * np.sin(t1 + t2)
    return np.stack([x, y], axis=1)


def loop_fk(L1, L2, q):
    out = []
    for t1, t2 in q.tolist():
        out.append((L1 * math.cos(t1) + L2 * math.cos(t1 + t2), L1 * math.sin(t1) + L2 * math.sin(t1 + t2)))
    return out


def timed(f, repeats):
    """Wall and CPU time of this thread (the CPU time does not count waiting for a core on a busy machine)."""
    wall, cpu = [], []
    for _ in range(repeats):
        t, c = time.perf_counter(), time.thread_time()
        f()
        cpu.append((time.thread_time() - c) * 1e3)
        wall.append((time.perf_counter() - t) * 1e3)
    return {"median_ms": round(statistics.median(wall), 2), "min_ms": round(min(wall), 2),
            "cpu_median_ms": round(statistics.median(cpu), 2), "repeats": repeats}


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--poses", type=int, default=1_000_000)
    parser.add_argument("--repeats", type=int, default=21)
    parser.add_argument("--no-loop", action="store_true", help="skip the per-pose Python loop (about 1 s)")
    args = parser.parse_args()
    robot = scarasim.Robot.preset("irb910sc-0.55")
    L1, L2 = robot.lengths
    q = np.random.default_rng(1).uniform(robot.q_min, robot.q_max, size=(args.poses, 2))
    robot.fk(q)  # first touch of the code and pages
    result = {
        "poses": args.poses,
        "scarasim_fk": timed(lambda: robot.fk(q), args.repeats),
        "numpy_vectorised": timed(lambda: numpy_fk(L1, L2, q), args.repeats),
    }
    if not args.no_loop:
        result["python_loop"] = timed(lambda: loop_fk(L1, L2, q), 3)
    result["max_difference_m"] = float(np.abs(robot.fk(q) - numpy_fk(L1, L2, q)).max())
    result["speed_up_vs_numpy"] = round(result["numpy_vectorised"]["median_ms"] / result["scarasim_fk"]["median_ms"], 2)
    result["cpu_speed_up_vs_numpy"] = round(result["numpy_vectorised"]["cpu_median_ms"] / result["scarasim_fk"]["cpu_median_ms"], 2)
    print(json.dumps(result, indent=1))


if __name__ == "__main__":
    main()
