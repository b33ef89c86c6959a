goal: [4, 0, 1]
goal: [3, 0, 1]
