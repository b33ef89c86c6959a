goal: [4, 0, 1]
spheres:
  - {center: [4, 0, 1], radius: 0.5}
