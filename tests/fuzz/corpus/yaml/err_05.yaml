robot: {joint_limits: [[1, 0], [0, 1]]}
