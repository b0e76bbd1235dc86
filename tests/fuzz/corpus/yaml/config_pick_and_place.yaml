# A pick-and-place cycle of an IRB 910SC-0.55 carrying 3 kg: from the pick point over a blended path to the
# place point and back, with dwells for gripping. Torque limits are assumptions (ABB publishes none).
name: pick_and_place
robot:
  preset: irb910sc-0.55
  payload: 3.0
  max_acceleration: [3000, 6000]
  max_torque: [60, 25]
start: {xy: [0.35, -0.20], elbow: righty}
motion:
  - {type: dwell, duration: 0.1}
  - {type: polyline, points: [[0.40, 0.0], [0.30, 0.25], [0.05, 0.35]], corner_radius: 0.05, speed: 1.0, accel: 5.0}
  - {type: dwell, duration: 0.1}
  - {type: polyline, points: [[0.30, 0.25], [0.40, 0.0], [0.35, -0.20]], corner_radius: 0.05, speed: 1.0, accel: 5.0}
simulate:
  controller: computed_torque
  controller_model: {payload: 0.0}   # the controller does not know the payload: tracking error shows it
