motion:
  - {type: line, to: [nan, inf]}
