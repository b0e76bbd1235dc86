name: anchors
robot:
  preset: irb910sc-0.55
  links:
    - &link {length: 0.30, com: 0.15, mass: 5.0, inertia: 0.0375}
    - *link
  max_velocity: &speeds [415, 659]
  max_acceleration: [3000, 6000]
  friction: {viscous: &zero [0, 0], coulomb: *zero, smoothing: 0.06}
start: {q: [0, 90], qd: *zero}
motion:
  - &move {type: line, to: [0.30, 0.20], speed: 0.5, accel: 2.0}
  - {type: dwell, duration: &d 0.1}
  - {type: dwell, duration: *d}
  - *move
simulate:
  controller: pd
  gains: {kp: [400, 400], kd: [40, 40]}
  controller_model: {max_velocity: *speeds, payload: 0}
