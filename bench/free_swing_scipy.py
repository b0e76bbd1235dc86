#!/usr/bin/python3
"""The source document's free-swing example integrated by a plain scientific-Python script (numpy +
scipy odeint), timed, and compared with scarasim's sim.csv against a tight reference solution.

Usage: bench/free_swing_scipy.py [--scarasim SIM.csv] [--repeats N]
Prints one JSON object: wall times (median of N), function evaluations, and the error of each
solution at t = 2 s and t = 10 s against a DOP853 reference at rtol 1e-13, with the reference's own
uncertainty (its difference from DOP853 at rtol 1e-12). The double pendulum is chaotic: errors grow by
about 1e4 every 2 s after t = 4 s, so the 10 s figures compare luck as much as accuracy.

The dynamics are written here again from the corrected equations (M11 without the source's extra
2 L1 lg2, inertia about the centre of mass, qdd = M^-1 (tau - b - g)), independently of scarasim's C++.
"""
import argparse
import csv
import json
import math
import statistics
import time

import numpy as np
from scipy.integrate import odeint, solve_ivp

L1, LG1, LG2 = 0.30, 0.15, 0.125
M1 = M2 = 1.0
I1, I2 = 1.0 * 0.30**2 / 3.0, 1.0 * 0.25**2 / 3.0  # entered as m L^2 / 3, as the source's code does
G = 9.81


def rhs(y, t):
    q1, q2, w1, w2 = y
    c2, s2 = math.cos(q2), math.sin(q2)
    m11 = I1 + I2 + M1 * LG1**2 + M2 * (L1**2 + LG2**2 + 2 * L1 * LG2 * c2)
    m12 = I2 + M2 * (LG2**2 + L1 * LG2 * c2)
    m22 = I2 + M2 * LG2**2
    h = M2 * L1 * LG2 * s2
    b1, b2 = -h * w2 * (2 * w1 + w2), h * w1 * w1
    g1 = (M1 * LG1 + M2 * L1) * G * math.cos(q1) + M2 * LG2 * G * math.cos(q1 + q2)
    g2 = M2 * LG2 * G * math.cos(q1 + q2)
    r1, r2 = -b1 - g1, -b2 - g2
    det = m11 * m22 - m12 * m12
    return [w1, w2, (m22 * r1 - m12 * r2) / det, (m11 * r2 - m12 * r1) / det]


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--scarasim", help="scarasim's sim.csv of configs/free_swing.yaml")
    parser.add_argument("--repeats", type=int, default=5)
    args = parser.parse_args()

    y0 = [math.radians(18.0), math.radians(18.0), 0.0, 0.0]
    t = np.linspace(0.0, 10.0, 1001)
    times, nfe = [], 0
    for _ in range(args.repeats):
        start = time.perf_counter()
        y, info = odeint(rhs, y0, t, rtol=1e-10, atol=1e-12, full_output=True, mxstep=100000)
        times.append(time.perf_counter() - start)
        nfe = int(info["nfe"][-1])
    def dop853(tol):
        sol = solve_ivp(lambda tt, yy: rhs(yy, tt), (0.0, 10.0), y0, method="DOP853", rtol=tol, atol=tol * 1e-2,
                        t_eval=[2.0, 10.0])
        return sol.y[:2, :]  # columns: t = 2, t = 10

    reference, coarser = dop853(1e-13), dop853(1e-12)
    at = {2.0: 200, 10.0: 1000}  # output rows of t = 2 s and 10 s
    result = {
        "odeint_wall_time_median_s": statistics.median(times),
        "odeint_rhs_evaluations": nfe,
        "reference": "scipy DOP853 rtol 1e-13 atol 1e-15",
    }
    for k, (tt, row) in enumerate(at.items()):
        result[f"reference_uncertainty_at_{tt:g}s_rad"] = float(np.max(np.abs(reference[:, k] - coarser[:, k])))
        result[f"odeint_error_at_{tt:g}s_rad"] = float(np.max(np.abs(y[row, :2] - reference[:, k])))
    if args.scarasim:
        with open(args.scarasim) as f:
            rows = list(csv.DictReader(f))
        for k, (tt, row) in enumerate(at.items()):
            assert abs(float(rows[row]["t"]) - tt) < 1e-12, "sim.csv must have rows every 0.01 s to t = 10 s"
            q = np.array([float(rows[row]["q1"]), float(rows[row]["q2"])])
            result[f"scarasim_error_at_{tt:g}s_rad"] = float(np.max(np.abs(q - reference[:, k])))
    print(json.dumps(result, indent=2))


if __name__ == "__main__":
    main()
