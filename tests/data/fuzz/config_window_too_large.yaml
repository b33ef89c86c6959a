perception:
  map:
    resolution_m: 0.01
