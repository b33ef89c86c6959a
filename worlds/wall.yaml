# A wall across the way to the goal: a waypoints flight runs into it (collision tests).
name: wall
ground: true
bounds: {min: [-3, -6, 0], max: [10, 6, 4]}
start: {position: [0, 0, 0]}
goal: [8, 0, 1.2]
walls:
  - {from: [4, -5], to: [4, 5], height: 3.0, thickness: 0.3}
