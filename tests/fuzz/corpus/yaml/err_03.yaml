robot: {links: [{length: -1, com: 2}]}
