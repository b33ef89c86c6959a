# A wall across the way whose near end lies beyond the world's bounds: the way round inside the
# bounds is the longer one (bounds tests: the mission keeps within the bounds).
name: bounded_wall
ground: true
bounds: {min: [-2, -1.5, 0], max: [10, 6, 3]}
start: {position: [0, 0, 0]}
goal: [8, 0, 1.2]
walls:
  - {from: [4, -2.5], to: [4, 4.0], height: 3.0, thickness: 0.3}
