#!/usr/bin/env python3
"""CVODE method against closed-loop stiffness: BDF, Adams and `auto` on the same tasks.

For each case (a controller, its gains, friction) and rtol, runs `scarasim run --no-plots` with
simulate.method = bdf, adams and auto, and prints steps, right-hand-side evaluations, the median of
the simulation's wall time (summary.json simulation.wall_time, the method's choice included) over
--repeat runs, the fastest mode auto measured and what it chose. The
threshold kStiffMode (include/scarasim/sim/method_choice.hpp) is where BDF starts to win.

  python3 bench/methods.py [--scarasim build/scarasim] [--repeat 5]
"""
import argparse, json, math, os, statistics, subprocess, sys, tempfile

TASK = """name: {name}
robot:
  preset: irb910sc-0.55
  max_acceleration: [3000, 6000]
  max_torque: [400, 200]
  payload: 2.0
{friction}
start: {{xy: [0.40, 0.00], elbow: righty}}
motion:
  - {{type: joint, to: {{xy: [0.40, 0.30], elbow: righty}}, duration: 1.0, profile: quintic}}
  - {{type: line,  to: [0.20, 0.40], speed: 0.5, accel: 2.0}}
  - {{type: dwell, duration: 0.2}}
simulate:
  controller: {controller}
{gains}
  rate: 100
  rtol: {rtol}
  method: {method}
"""

def cases():
    for kp in (1e2, 1e3, 1e4, 1e5):
        kd = 2 * math.sqrt(kp)
        yield f"pd kp {kp:g}", "pd", f"  gains: {{kp: [{kp:g}, {kp:g}], kd: [{kd:g}, {kd:g}]}}", ""
    yield "computed torque kp 400", "computed_torque", "  gains: {kp: [400, 400], kd: [40, 40]}", ""
    yield "feedforward", "feedforward", "", ""
    for eps in (1.0, 0.0573):
        yield (f"feedforward, Coulomb eps {eps} deg/s", "feedforward", "",
               f"  friction: {{viscous: [0.5, 0.2], coulomb: [2.0, 1.0], smoothing: {eps}}}")
        yield (f"pd kp 1e4, Coulomb eps {eps} deg/s", "pd", "  gains: {kp: [1e4, 1e4], kd: [200, 200]}",
               f"  friction: {{viscous: [0.5, 0.2], coulomb: [2.0, 1.0], smoothing: {eps}}}")

def run(exe, text, repeat):
    with tempfile.TemporaryDirectory() as d:
        path = os.path.join(d, "t.yaml")
        open(path, "w").write(text)
        walls = []
        for _ in range(repeat):
            p = subprocess.run([exe, "run", path, "-o", os.path.join(d, "out"), "-q", "--no-plots"],
                               capture_output=True, text=True)
            if p.returncode not in (0, 1):
                return None, p.stderr.strip()
            s = json.load(open(os.path.join(d, "out", "summary.json")))["simulation"]
            walls.append(s["wall_time"])  # the simulation's own time (choice of method included)
        return s | {"median_ms": 1e3 * statistics.median(walls)}, ""

def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--scarasim", default=os.path.join(os.path.dirname(__file__), "..", "build", "scarasim"))
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--rtol", default="1e-8,1e-10")
    a = ap.parse_args()
    print(f"{'case':40} {'rtol':>6} {'mode 1/s':>9} | {'bdf steps':>9} {'rhs':>6} {'ms':>6} | "
          f"{'adams steps':>11} {'rhs':>6} {'ms':>6} | auto")
    for name, controller, gains, friction in cases():
        for rtol in a.rtol.split(","):
            row = {}
            for method in ("bdf", "adams", "auto"):
                s, err = run(a.scarasim, TASK.format(name="m", friction=friction, controller=controller,
                                                     gains=gains, rtol=rtol, method=method), a.repeat)
                if s is None:
                    sys.exit(f"{name} {method}: {err}")
                row[method] = s
            b, ad, au = row["bdf"], row["adams"], row["auto"]
            print(f"{name:40} {rtol:>6} {au['fastest_mode']:9.3g} | {b['steps']:9d} {b['rhs_evaluations']:6d} "
                  f"{b['median_ms']:6.1f} | {ad['steps']:11d} {ad['rhs_evaluations']:6d} {ad['median_ms']:6.1f} | "
                  f"{au['method']} {au['median_ms']:6.1f}", flush=True)

main()
