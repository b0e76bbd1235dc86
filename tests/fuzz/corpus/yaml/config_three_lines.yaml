# Three linear segments with jerk-limited (S-curve) time scaling.
name: three_lines
robot: {preset: irb910sc-0.55}
start: {xy: [0.40, -0.20], elbow: righty}
motion:
  - {type: line, to: [0.40, 0.20], speed: 1.0, accel: 6.0, jerk: 80}
  - {type: line, to: [0.15, 0.35], speed: 1.0, accel: 6.0, jerk: 80}
  - {type: line, to: [0.25, 0.10], speed: 1.0, accel: 6.0, jerk: 80}
simulate: {controller: computed_torque}
