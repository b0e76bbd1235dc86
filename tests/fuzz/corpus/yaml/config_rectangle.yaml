# A rectangle 0.20 x 0.12 m rotated by 15 deg, with 20 mm corner fillets so the tip never stops.
name: rectangle
robot: {preset: irb910sc-0.55}
start: {xy: [0.25, -0.05], elbow: righty}
motion:
  - {type: rectangle, size: [0.20, 0.12], rotation: 15, corner_radius: 0.02, speed: 0.5, accel: 3.0}
simulate: {controller: computed_torque}
