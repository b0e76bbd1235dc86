# Time-optimal along three tangent pieces (a line, a quarter arc tangent to it, a line tangent to the
# arc) and then round a corner: the tangent junctions are blended (optimised as one path, the arm does
# not stop there), the corner is not (it stops). The IRB 910SC-0.55 with 3 kg under the cycle's assumed
# limits (configs/cycle_3kg.yaml) and assumed joint friction.
name: blended_path
robot:
  preset: irb910sc-0.55
  payload: 3.0
  max_acceleration: [6000, 12000]                  # deg/s^2, assumed
  max_torque: [60, 25]                             # N m, assumed
  friction: {viscous: [1, 0.5], coulomb: [2, 1]}   # N m s/rad, N m, assumed
start: {xy: [0.40, -0.15], elbow: righty}
motion:
  - {type: line, to: [0.40, 0.05], profile: time_optimal}
  - {type: arc, center: [0.30, 0.05], to: [0.30, 0.15], profile: time_optimal}
  - {type: line, to: [0.15, 0.15], profile: time_optimal}
  - {type: line, to: [0.15, 0.30], profile: time_optimal}   # round a corner: from rest
simulate: {controller: computed_torque}
