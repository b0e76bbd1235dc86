motion:
  - {type: bezier, points: [[0, 0]]}
