name: all_motions
robot: {preset: irb910sc-0.55, max_acceleration: [3000, 6000], max_torque: [60, 25]}
start: {xy: [0.40, 0.0], elbow: righty}
motion:
  - {type: joint, to: {xy: [0.40, 0.30], elbow: righty}, duration: 1.0, profile: quintic}
  - {type: joint, to: {q: [10, 45]}, jerk: 100000, profile: scurve}
  - {type: joint, to: {q: [0, 90]}, profile: time_optimal, grid: 200}
  - {type: line, to: [0.20, 0.40], speed: 0.5, accel: 2.0, profile: trapezoid, elbow: righty}
  - {type: arc, center: [0.3, 0.3], to: [0.2, 0.4], direction: cw, duration: 1}
  - {type: circle, center: [0.3, 0.35], radius: 0.1, direction: ccw, speed: 0.3, accel: 1, jerk: 20}
  - {type: rectangle, size: [0.1, 0.05], rotation: 30, center: [0.25, 0.35], corner_radius: 0.01, direction: cw, duration: 2}
  - {type: polyline, points: [[0.3, 0.3], [0.35, 0.2], [0.4, 0.0]], corner_radius: 0.02, profile: time_optimal}
  - {type: polyline, points: [0.35, 0.05, 0.30, 0.10], speed: 0.2}
  - {type: bezier, points: [[0.3, 0.2], [0.2, 0.3]], duration: 1}
  - {type: bezier, points: [[0.3, 0.2], [0.2, 0.3], [0.25, 0.35]], speed: 0.4, accel: 2}
  - {type: dwell, duration: 0.5}
simulate:
  controller: computed_torque
  duration: 20
  initial: {q: [18, 18], qd: [0, 0]}
  controller_model:
    links: [{mass: 5}, {mass: 4, inertia: 0.02}]
    gravity: [0, 0]
    joint_limits: [-140, 140, -150, 150]
    max_velocity: [415, 659]
    max_acceleration: [3000, 6000]
    max_torque: [60, 25]
    friction: {viscous: [0.1, 0.1], coulomb: [0.5, 0.5], smoothing: 0.1}
    payload: 2
output: {dir: out/all, plots: yes}
