motion:
  - {type: dwell, duration: 1}
simulate: {rtol: 2}
