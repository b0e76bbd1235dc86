# Cartesian linear interpolation, two segments (the source's operational-space demonstration).
name: two_lines
robot: {preset: irb910sc-0.55}
start: {xy: [0.45, -0.10], elbow: righty}
motion:
  - {type: line, to: [0.35, 0.25], speed: 0.8, accel: 4.0}
  - {type: line, to: [0.05, 0.40], speed: 0.8, accel: 4.0}
simulate: {controller: computed_torque}
