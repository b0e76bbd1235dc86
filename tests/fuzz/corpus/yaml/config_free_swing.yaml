# The source's dynamics example: a vertical two-link arm released at rest from (18, 18) deg under gravity,
# no torque. Inertias entered as m L^2 / 3 as in the source's code (about the link end; see the README).
name: free_swing
robot:
  links:
    - {length: 0.30, com: 0.15, mass: 1.0, inertia: 0.03}
    - {length: 0.25, com: 0.125, mass: 1.0, inertia: 0.0208333333333333333}
  gravity: [0, -9.81]
  joint_limits: [[-36000, 36000], [-36000, 36000]]   # free to turn: the arm may swing over
start: {q: [18, 18]}
simulate:
  controller: none
  duration: 10.0
  rate: 100
  method: adams
  rtol: 1.0e-10
  atol: 1.0e-12
