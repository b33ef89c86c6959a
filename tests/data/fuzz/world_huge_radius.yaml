goal: [4, 0, 1]
cylinders:
  - {center: [0, 0], radius: 1e12}
