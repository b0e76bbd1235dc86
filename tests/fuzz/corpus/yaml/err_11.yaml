motion:
  - {type: warp}
