motion: {type: dwell}
