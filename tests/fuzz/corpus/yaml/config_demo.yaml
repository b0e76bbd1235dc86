# The contract's demo: a joint move to a point, then a straight line of the tip, on the IRB 910SC-0.55.
name: demo
robot:
  preset: irb910sc-0.55
  max_acceleration: [3000, 6000]    # deg/s^2 (assumed; ABB publishes none)
  max_torque: [40, 20]              # N m (assumed)
start: {xy: [0.40, 0.00], elbow: righty}
motion:
  - {type: joint, to: {xy: [0.40, 0.30], elbow: righty}, duration: 1.0, profile: quintic}
  - {type: line,  to: [0.20, 0.40], speed: 0.5, accel: 2.0}
  - {type: dwell, duration: 0.2}
simulate:
  controller: computed_torque
  gains: {kp: [400, 400], kd: [40, 40]}
  rate: 1000
  rtol: 1.0e-8
  atol: 1.0e-10
output:
  plots: true
