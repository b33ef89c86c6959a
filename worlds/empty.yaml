# Ground only: for controller tests and tuning.
name: empty
ground: true
bounds: {min: [-10, -10, 0], max: [10, 10, 5]}
start: {position: [0, 0, 0]}
goal: [4, 0, 1.2]
