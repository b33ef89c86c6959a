goal: !max [4, 0, 1]
