goal: [4, 0, 1]
rings:
  - {center: [2, 0, 1]}
boxes:
  - {center: [1e308, 0, 1], size: [1, 1, 1]}
