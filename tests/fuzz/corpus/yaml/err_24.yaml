motion:
  - {type: line, to: [0.3, 0.1], speed: 1, speed: 2}
