robot: {links: [{length: 0.3}]}
