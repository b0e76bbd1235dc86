robot: 1
robot: 2
