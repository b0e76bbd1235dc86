robot: {joint_limits: [1, 2, 3]}
