output: {plots: maybe}
