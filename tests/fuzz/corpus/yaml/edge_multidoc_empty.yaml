name:
robot: {}
start: ~
motion: []
simulate: {duration: 1}
---
name: second
