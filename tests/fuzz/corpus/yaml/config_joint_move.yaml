# Joint interpolation (the source's "Joint-Space" demonstration): both joints start and stop together;
# with no duration the slowest joint under its velocity and acceleration limits sets the time.
name: joint_move
robot:
  preset: irb910sc-0.55
  max_acceleration: [2000, 4000]   # deg/s^2 (assumed)
start: {q: [-60, 90]}
motion:
  - {type: joint, to: {q: [60, 30]}, profile: trapezoid}
  - {type: joint, to: {xy: [0.30, -0.25], elbow: righty}, profile: quintic}
  - {type: joint, to: {q: [0, 90]}, profile: scurve, jerk: 40000}
simulate: {controller: computed_torque}
