# The gear-ratio study of README "Drive trains": the 300 mm cycle of drives_0.55.yaml (out, 0.1 s dwell
# for the gripper, back, 0.1 s dwell) under the time-optimal profile with the drives as the only torque
# limits (ABB's joint speeds stay), swept over the payload and both gear ratios: 3 x 19 x 5 = 285 runs.
# The drive figures are ASSUMED (see drives_0.55.yaml). Run and plot: scripts/gear_ratio_study.sh [-o DIR].
name: gear_ratio_study
robot:
  preset: irb910sc-0.55
  payload: 3.0
  drives:
    - {gear_ratio: 80, rotor_inertia: 0.39e-4, efficiency: 0.8,
       friction: {viscous: 2.0e-5, coulomb: 0.02},
       torque_speed: [[0, 3.8], [4000, 3.8], [6000, 2.0]],
       rated_torque: 1.27, max_speed: 6000}
    - {gear_ratio: 50, rotor_inertia: 0.16e-4, efficiency: 0.8,
       friction: {viscous: 1.0e-5, coulomb: 0.01},
       torque_speed: [[0, 2.23], [4000, 2.23], [6000, 1.1]],
       rated_torque: 0.637, max_speed: 6000}
start: {xy: [0.40, -0.15], elbow: righty}
motion:
  - {type: line, to: [0.40, 0.15], profile: time_optimal}
  - {type: dwell, duration: 0.1}
  - {type: line, to: [0.40, -0.15], profile: time_optimal}
  - {type: dwell, duration: 0.1}
sweep:
  robot.payload: [0, 3, 6]
  robot.drives[0].gear_ratio: {from: 20, to: 200, steps: 19}
  robot.drives[1].gear_ratio: [20, 35, 50, 80, 120]
simulate: {controller: computed_torque}
output: {plots: false}
