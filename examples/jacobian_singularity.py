#!/usr/bin/env python3
"""Differential kinematics (the source's Jacobian and singular Jacobian): det J = L1 L2 sin(theta2)
over the joint space, zero at theta2 = 0 (stretched) and +-180 deg (folded); and the velocity
ellipses {J qd : |qd| = 1} along a line of the tip towards the stretched pose, collapsing there.

Usage: examples/jacobian_singularity.py [OUT_DIR]   writes jacobian_singularity.png."""
import pathlib
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

import scarasim


def main(out_dir):
    robot = scarasim.Robot.preset("irb910sc-0.55")
    q1, q2 = np.meshgrid(np.linspace(-np.pi, np.pi, 181), np.linspace(-np.pi, np.pi, 181))
    q = np.stack([q1.ravel(), q2.ravel()], axis=1)
    det = robot.jacobian_determinant(q).reshape(q1.shape)       # [m^2], one C++ loop over 32 761 poses
    fig, (a, b) = plt.subplots(1, 2, figsize=(12, 5.5))
    c = a.contourf(np.degrees(q1), np.degrees(q2), det, levels=21, cmap="RdBu")
    a.contour(np.degrees(q1), np.degrees(q2), det, levels=[0.0], colors="k", linewidths=1.5)
    fig.colorbar(c, ax=a, label="det J [m²]")
    a.set_xlabel("θ1 [deg]")
    a.set_ylabel("θ2 [deg]")
    a.set_title("det J = L1 L2 sin θ2: singular at θ2 = 0, ±180°")

    # Along the x axis towards the reach: the ellipses J u, |u| = 1, flatten to a segment.
    xs = np.linspace(0.15, 0.549, 8)
    points = np.stack([xs, np.zeros_like(xs)], axis=1)
    sol = robot.ik(points, elbow="righty")
    J = robot.jacobian(sol["q"])
    u = np.stack([np.cos(np.linspace(0, 2 * np.pi, 100)), np.sin(np.linspace(0, 2 * np.pi, 100))])
    for k in range(len(xs)):
        tip, elbow = robot.fk(sol["q"][k], elbow=True)
        ellipse = (J[k] @ u) * 0.04                             # tip velocity per 1 rad/s, scaled for the plot
        b.plot(tip[0] + ellipse[0], tip[1] + ellipse[1], color="tab:red", lw=1)
        b.plot([0, elbow[0], tip[0]], [0, elbow[1], tip[1]], color="0.6", lw=1)
    sigma = np.linalg.svd(J, compute_uv=False)
    b.set_title("velocity ellipses J·u, |u| = 1: min singular value %.3f → %.4f m/rad" % (sigma[0, 1], sigma[-1, 1]),
                fontsize=10)
    b.set_aspect("equal")
    b.set_xlabel("x [m]")
    b.set_ylabel("y [m]")
    path = pathlib.Path(out_dir) / "jacobian_singularity.png"
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    print(path)


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else ".")
