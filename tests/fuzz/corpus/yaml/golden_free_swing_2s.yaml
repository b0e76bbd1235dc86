# Golden regression task: the source's free swing for 2 s.
name: free_swing_2s
robot:
  links:
    - {length: 0.30, com: 0.15, mass: 1.0, inertia: 0.03}
    - {length: 0.25, com: 0.125, mass: 1.0, inertia: 0.0208333333333333333}
  gravity: [0, -9.81]
  joint_limits: [[-36000, 36000], [-36000, 36000]]
start: {q: [18, 18]}
simulate: {controller: none, duration: 2.0, rate: 50, method: adams, rtol: 1.0e-10, atol: 1.0e-12}
output: {plots: false}
