# Golden regression task: a filleted rectangle with a 2 kg payload under feedforward torque, friction on.
name: rectangle_feedforward
robot:
  preset: irb910sc-0.55
  payload: 2.0
  friction: {viscous: [0.2, 0.1], coulomb: [0.5, 0.2], smoothing: 1.0}
start: {xy: [0.25, -0.05], elbow: righty}
motion:
  - {type: rectangle, size: [0.20, 0.12], rotation: 15, corner_radius: 0.02, speed: 0.5, accel: 3.0}
simulate: {controller: feedforward, rate: 100, rtol: 1.0e-10, atol: 1.0e-12}
output: {plots: false}
