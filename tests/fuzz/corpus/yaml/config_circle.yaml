# A full circle of the tip (centre 0.35, 0.0, radius 0.1), counter-clockwise.
name: circle
robot: {preset: irb910sc-0.55}
start: {xy: [0.45, 0.0], elbow: righty}
motion:
  - {type: circle, center: [0.35, 0.0], radius: 0.10, speed: 0.6, accel: 3.0}
simulate: {controller: computed_torque}
