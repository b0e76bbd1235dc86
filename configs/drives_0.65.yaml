# The 300 mm cycle of cycle_3kg.yaml on the IRB 910SC-0.65 with drive trains. The drive figures are
# ASSUMED: typical catalogue values of a 400 W (joint 1) and a 200 W (joint 2) low-inertia AC servo motor
# (rated 1.27 / 0.637 N m, peak 3.8 / 2.23 N m to 4000 rpm falling to 6000 rpm, rotor 0.39e-4 / 0.16e-4
# kg m^2) behind strain-wave gears of 80:1 and 50:1 (efficiency 0.8). ABB publishes none of them.
# check prints each motor's sizing figures; plan.csv and sim.csv gain w_m1,w_m2,tau_m1,tau_m2.
name: drives_0.65
robot:
  preset: irb910sc-0.65
  payload: 3.0
  max_acceleration: [6000, 12000]   # deg/s^2 (assumed, as in cycle_3kg.yaml)
  max_torque: [60, 25]              # N m (assumed)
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
  - {type: line, to: [0.40, -0.15], profile: time_optimal}
simulate: {controller: computed_torque}
