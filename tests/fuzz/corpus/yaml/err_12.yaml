motion:
  - {type: joint, to: {q: [1, 2], xy: [1, 2]}}
