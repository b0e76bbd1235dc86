motion:
  - {type: joint, to: {q: [0, 0]}, grid: 5.5}
