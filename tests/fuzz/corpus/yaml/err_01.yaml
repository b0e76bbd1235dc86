name: bad/name
