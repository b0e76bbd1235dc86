#!/usr/bin/env python3
"""Motion planning (the source's joint-space and Cartesian-space linear interpolation): the same two
points joined by a joint move (both joints interpolated together: the tip runs along a curve) and by
a straight line of the tip (the joints follow the inverse kinematics), planned by scarasim.plan with
the inverse-dynamics torques each needs.

Usage: examples/interpolation.py [OUT_DIR]   writes interpolation.png."""
import pathlib
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

import scarasim

TASK = """
name: {name}
robot: {{preset: irb910sc-0.55}}
start: {{xy: [0.45, -0.20], elbow: righty}}
motion:
  - {motion}
simulate: {{rate: 200}}
"""
MOVES = {
    "joint interpolation": "{type: joint, to: {xy: [0.10, 0.40], elbow: righty}, duration: 1.0, profile: quintic}",
    "Cartesian (straight line)": "{type: line, to: [0.10, 0.40], duration: 1.0, profile: quintic}",
}


def main(out_dir):
    fig, (a, b, c) = plt.subplots(1, 3, figsize=(15, 4.8))
    for (label, motion), colour in zip(MOVES.items(), ["tab:blue", "tab:orange"]):
        task = scarasim.Task.from_string(TASK.format(name=label.split()[0], motion=motion))
        p = scarasim.plan(task)
        assert p.info["feasible"], p.info["violations"]
        a.plot(p["x"], p["y"], color=colour, lw=2, label=label)
        for k in np.linspace(0, p.rows - 1, 6).astype(int):
            tip, elbow = task.robot.fk([p["q1"][k], p["q2"][k]], elbow=True)
            a.plot([0, elbow[0], tip[0]], [0, elbow[1], tip[1]], color=colour, alpha=0.35, lw=1)
        b.plot(p["t"], np.degrees(p["q1"]), color=colour, label=label + ": θ1")
        b.plot(p["t"], np.degrees(p["q2"]), color=colour, ls="--", label=label + ": θ2")
        c.plot(p["t"], p["tau1"], color=colour, label=label + ": τ1")
        c.plot(p["t"], p["tau2"], color=colour, ls="--", label=label + ": τ2")
    a.set_aspect("equal")
    a.set_xlabel("x [m]")
    a.set_ylabel("y [m]")
    a.set_title("tip paths")
    a.legend(fontsize=8)
    b.set_xlabel("t [s]")
    b.set_ylabel("joint angle [deg]")
    b.set_title("joints")
    b.legend(fontsize=7)
    c.set_xlabel("t [s]")
    c.set_ylabel("torque [N m]")
    c.set_title("inverse-dynamics torques")
    c.legend(fontsize=7)
    fig.tight_layout()
    path = pathlib.Path(out_dir) / "interpolation.png"
    fig.savefig(path, dpi=100)
    print(path)


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else ".")
