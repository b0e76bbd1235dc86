#!/usr/bin/env python3
"""The work envelope (the source's envelope pictures): where each elbow configuration reaches within
the joint limits (theta1 +-140 deg, theta2 +-150 deg), and the boundary curves, the images of the
joint-range edges. Behind the base only one elbow reaches.

Usage: examples/envelope.py [OUT_DIR]   writes envelope.png."""
import pathlib
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

import scarasim


def main(out_dir):
    robot = scarasim.Robot.preset("irb910sc-0.55")
    env = robot.envelope(cells=301)
    both = env["righty"] & env["lefty"]
    image = np.zeros(both.shape)
    image[env["righty"]] = 1
    image[env["lefty"]] = 2
    image[both] = 3
    fig, ax = plt.subplots(figsize=(6.5, 6))
    extent = [env["x"][0], env["x"][-1], env["y"][0], env["y"][-1]]
    colours = matplotlib.colors.ListedColormap(["white", "tab:blue", "tab:orange", "tab:green"])
    ax.imshow(image, origin="lower", extent=extent, cmap=colours, vmin=0, vmax=3, interpolation="nearest", alpha=0.6)
    for curve in robot.envelope_boundary(samples=181):
        ax.plot(curve["points"][:, 0], curve["points"][:, 1], color="k", lw=0.8)
    handles = [matplotlib.patches.Patch(color=c, alpha=0.6, label=l)
               for c, l in [("tab:blue", "righty only"), ("tab:orange", "lefty only"), ("tab:green", "both")]]
    ax.legend(handles=handles, loc="lower left")
    area = env["step"] ** 2
    ax.set_title("work envelope: righty %.3f m², lefty %.3f m², either %.3f m²"
                 % (env["righty"].sum() * area, env["lefty"].sum() * area, (env["righty"] | env["lefty"]).sum() * area),
                 fontsize=10)
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    path = pathlib.Path(out_dir) / "envelope.png"
    fig.savefig(path, dpi=100)
    print(path)


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else ".")
