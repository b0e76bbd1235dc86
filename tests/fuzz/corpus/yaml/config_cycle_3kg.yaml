# The standard SCARA cycle's horizontal part: 300 mm there and back, as fast as the IRB 910SC-0.55 can
# with 3 kg, time-optimal under its torque, speed and acceleration limits. The torque and acceleration
# limits are assumptions (ABB publishes none); cycle_0kg.yaml and cycle_6kg.yaml differ only in payload.
name: cycle_3kg
robot:
  preset: irb910sc-0.55
  payload: 3.0
  max_acceleration: [6000, 12000]   # deg/s^2
  max_torque: [60, 25]              # N m
start: {xy: [0.40, -0.15], elbow: righty}
motion:
  - {type: line, to: [0.40, 0.15], profile: time_optimal}
  - {type: line, to: [0.40, -0.15], profile: time_optimal}
simulate: {controller: computed_torque}
