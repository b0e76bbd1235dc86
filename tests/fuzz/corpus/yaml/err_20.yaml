simulate: {duration: 1e300, rate: 1000}
