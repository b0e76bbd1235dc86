name: merge
base: &b {type: dwell, duration: 1}
motion:
  - <<: *b
