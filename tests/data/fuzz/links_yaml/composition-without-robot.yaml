compositions:
  - {name: c, object: flat-box}
