goal: [4, 0, 1]
spheres:
  - {center: [1e308, 0, 1], radius: 1}
