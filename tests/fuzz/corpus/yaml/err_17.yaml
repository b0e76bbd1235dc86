motion:
  - {type: dwell, duration: 1}
simulate: {rate: 1e9}
