name: bom_crlf
robot:
  preset: irb910sc-0.55
start: {q: [0, 90]}
motion:
  - type: dwell
    duration: 0.1
  - {type: line, to: [0.3, 0.3], speed: 0.5, accel: 2}
simulate:
  controller: pd
