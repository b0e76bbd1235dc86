# Bezier smoothing (the source's smoothed path): a cubic Bezier from the start through two control points
# to the end, then a quadratic one back.
name: bezier
robot: {preset: irb910sc-0.55}
start: {xy: [0.45, -0.15], elbow: righty}
motion:
  - {type: bezier, points: [[0.50, 0.20], [0.10, 0.15], [0.20, 0.40]], speed: 0.6, accel: 3.0}
  - {type: bezier, points: [[0.45, 0.40], [0.45, -0.15]], duration: 1.2}
simulate: {controller: computed_torque}
