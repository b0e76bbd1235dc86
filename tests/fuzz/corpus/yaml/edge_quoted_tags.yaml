%YAML 1.2
---
"name": 'quoted'
robot:
  "preset": "irb910sc-0.65"
  payload: !!float "2.5"
  gravity: [!!int 0, "-9.81"]
start: {q: ["0", '90']}
motion:
  - type: 'line'
    to: [+0.3, 2e-1]
    duration: .5
  - type: dwell
    duration: |-
      0.25
  - type: dwell
    duration: >-
      1
simulate:
  controller: "none"
  duration: 1.0e+0
...
