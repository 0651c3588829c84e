confidence:
  weights: [1, 2]
