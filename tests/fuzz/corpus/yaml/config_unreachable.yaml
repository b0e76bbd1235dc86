# A path with unreachable points: the second line leaves the work envelope (reach 0.55 m).
# scarasim reports where (exit code 1) and arm.png marks the unreachable samples.
name: unreachable
robot: {preset: irb910sc-0.55}
start: {xy: [0.40, 0.00], elbow: righty}
motion:
  - {type: line, to: [0.30, 0.30], speed: 0.5, accel: 2.0}
  - {type: line, to: [0.55, 0.35], speed: 0.5, accel: 2.0}
simulate: {controller: computed_torque}
