# block and flow styles mixed, comments everywhere
name: mix   # trailing comment
robot:
  preset: irb910sc-0.45
  gravity: [0, -9.81]
  joint_limits:
    - [-140, 140]
    - [-150, 150]
  links: [{length: 0.2, com: 0.1, mass: 3.5, inertia: 0.0117},
          {length: 0.25, com: 0.125,
           mass: 4.0, inertia: 0.0208}]
  max_torque:
    - 60
    - 25
  payload: 1.5
start:
  xy: [0.30, 0.10]
  elbow: lefty
motion:
  -
    type: joint
    to:
      q: [10, 45]
    duration: 0.5
    profile: cubic
  - type: dwell
    duration: 0
simulate: {controller: feedforward, rate: 500, rtol: 1e-9, atol: 1e-12, method: adams}
output:
  dir: out/mix
  plots: false
