#!/usr/bin/python3
"""Writes a parameter sweep of task files: payload 0..6 kg x path speeds, the demo's line move.
Usage: bench/make_sweep.py DIR [COUNT]   (COUNT tasks, default 1000)"""
import os
import sys

out = sys.argv[1]
count = int(sys.argv[2]) if len(sys.argv) > 2 else 1000
os.makedirs(out, exist_ok=True)
payloads = 40
speeds = max(1, count // payloads)
n = 0
for i in range(payloads):
    for j in range(speeds):
        if n == count:
            break
        payload = 6.0 * i / (payloads - 1)
        speed = 0.2 + 1.3 * j / max(1, speeds - 1)
        with open(os.path.join(out, f"sweep_{n:04d}.yaml"), "w") as f:
            f.write(f"""name: sweep_{n:04d}
robot: {{preset: irb910sc-0.55, payload: {payload:.6g}, max_torque: [60, 25]}}
start: {{xy: [0.40, 0.00], elbow: righty}}
motion:
  - {{type: line, to: [0.20, 0.40], speed: {speed:.6g}, accel: 4.0}}
  - {{type: line, to: [0.40, 0.00], speed: {speed:.6g}, accel: 4.0}}
simulate: {{controller: computed_torque, rate: 200}}
output: {{plots: false}}
""")
        n += 1
print(n)
