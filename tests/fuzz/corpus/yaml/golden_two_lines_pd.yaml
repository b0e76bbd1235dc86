# Golden regression task: two lines under PD control (rate 100 keeps the golden files small).
name: two_lines_pd
robot: {preset: irb910sc-0.55}
start: {xy: [0.45, -0.10], elbow: righty}
motion:
  - {type: line, to: [0.35, 0.25], speed: 0.8, accel: 4.0}
  - {type: line, to: [0.05, 0.40], speed: 0.8, accel: 4.0}
simulate: {controller: pd, gains: {kp: [2000, 800], kd: [60, 20]}, rate: 100, rtol: 1.0e-10, atol: 1.0e-12}
output: {plots: false}
