facts:
  - {object: flat-box}
