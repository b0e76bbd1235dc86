#!/usr/bin/env python3
"""Dynamics (the source's Euler-Lagrange example): the vertical two-link arm released at rest from
(18, 18) deg swings under gravity with no torque (configs/free_swing.yaml: CVODE's Adams method at
rtol 1e-10). With neither torque nor friction its energy T + U stays constant: the plot shows how
closely the integration keeps it.

Usage: examples/free_swing.py [OUT_DIR]   writes free_swing.png."""
import pathlib
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

import scarasim

CONFIG = pathlib.Path(__file__).resolve().parent.parent / "configs" / "free_swing.yaml"


def main(out_dir):
    task = scarasim.load_task(str(CONFIG))
    sim = scarasim.simulate(task)                     # released GIL; sim.csv's columns as arrays
    fig, (a, b, c) = plt.subplots(1, 3, figsize=(15, 4.8))
    a.plot(sim["t"], np.degrees(sim["q1"]), label="θ1")
    a.plot(sim["t"], np.degrees(sim["q2"]), label="θ2")
    a.set_xlabel("t [s]")
    a.set_ylabel("joint angle [deg]")
    a.set_title("free swing from (18°, 18°)")
    a.legend()
    drift = sim["energy"] - sim["energy"][0]
    b.plot(sim["t"], drift)
    b.set_xlabel("t [s]")
    b.set_ylabel("E(t) − E(0) [J]")
    b.set_title("energy drift (max |ΔE| / |E0| = %.1e)" % sim.info["energy_drift"])
    for k in range(0, sim.rows, max(1, sim.rows // 40)):
        tip, elbow = task.robot.fk([sim["q1"][k], sim["q2"][k]], elbow=True)
        c.plot([0, elbow[0], tip[0]], [0, elbow[1], tip[1]], color="tab:blue", alpha=0.25, lw=1)
    c.plot(sim["x"], sim["y"], color="tab:red", lw=0.6, label="tip")
    c.set_aspect("equal")
    c.set_xlabel("x [m]")
    c.set_ylabel("y [m] (gravity along −y)")
    c.set_title("%d steps, %d right-hand-side evaluations" % (sim.info["steps"], sim.info["rhs_evaluations"]))
    c.legend()
    fig.tight_layout()
    path = pathlib.Path(out_dir) / "free_swing.png"
    fig.savefig(path, dpi=100)
    print(path)


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else ".")
