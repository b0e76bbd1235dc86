robot: {preset: nope}
