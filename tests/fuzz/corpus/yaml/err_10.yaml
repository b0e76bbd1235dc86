start: {xy: [0.1, 0.1], elbow: sideways}
