robot: {max_velocity: [0, -1]}
