robot: {friction: {viscous: [-1, 0], coulomb: [0]}}
