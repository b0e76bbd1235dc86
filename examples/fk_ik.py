#!/usr/bin/env python3
"""Forward and inverse kinematics (the source's first demonstration): a target point reached in both
elbow configurations, righty (theta2 >= 0, the source's cfg 1) and lefty (theta2 <= 0, cfg 2), each
drawn as the arm, with FK of the IK solution landing on the point.

Usage: examples/fk_ik.py [OUT_DIR]   writes fk_ik.png (default: the current folder)."""
import pathlib
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

import scarasim


def main(out_dir):
    robot = scarasim.Robot.preset("irb910sc-0.55")
    target = np.array([0.35, 0.25])                       # [m]
    solutions = robot.ik(target, elbow="both")
    fig, ax = plt.subplots(figsize=(6, 6))
    for name, colour in [("righty", "tab:blue"), ("lefty", "tab:orange")]:
        s = solutions[name]
        assert s["ok"], s["status"]
        tip, elbow = robot.fk(s["q"], elbow=True)         # FK of the IK solution: back to the target
        assert np.allclose(tip, target, atol=1e-12)
        ax.plot([0, elbow[0], tip[0]], [0, elbow[1], tip[1]], "-o", color=colour, lw=3,
                label="%s: q = (%.1f, %.1f) deg" % (name, *np.degrees(s["q"])))
    ax.plot(*target, "k*", ms=14, label="target (%.2f, %.2f) m" % tuple(target))
    ring = np.linspace(0, 2 * np.pi, 400)
    ax.plot(robot.reach * np.cos(ring), robot.reach * np.sin(ring), "k:", lw=0.8, label="reach %.2f m" % robot.reach)
    ax.set_aspect("equal")
    ax.set_xlim(-0.6, 0.6)
    ax.set_ylim(-0.6, 0.6)
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_title("IRB 910SC-0.55: inverse kinematics, both elbows")
    ax.legend(loc="lower left", fontsize=8)
    path = pathlib.Path(out_dir) / "fk_ik.png"
    fig.savefig(path, dpi=100)
    print(path)


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else ".")
