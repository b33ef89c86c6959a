# The demo world: pillars stand on the straight way from the start to the goal, so the
# autonomous mission (a global trajectory straight to the goal, no waypoints) must see them with
# its camera and replan round each; more pillars either side make it a small forest.
name: demo
ground: true
bounds: {min: [-3, -6, 0], max: [20, 6, 3.5]}
time_limit_s: 120
start: {position: [0, 0, 0], yaw_deg: 0}
goal: [16, 0, 1.2]
cylinders:
  # on the way
  - {center: [5.0, 0.0], radius: 0.4, z_max: 4}
  - {center: [9.0, 0.5], radius: 0.35, z_max: 4}
  - {center: [12.5, -0.4], radius: 0.4, z_max: 4}
  # either side
  - {center: [3.5, 2.4], radius: 0.3, z_max: 4}
  - {center: [6.8, -2.1], radius: 0.35, z_max: 4}
  - {center: [7.5, 2.9], radius: 0.3, z_max: 4}
  - {center: [10.6, -2.6], radius: 0.4, z_max: 4}
  - {center: [11.0, 2.2], radius: 0.3, z_max: 4}
  - {center: [14.2, 2.0], radius: 0.35, z_max: 4}
  - {center: [14.6, -2.4], radius: 0.3, z_max: 4}
  - {center: [8.0, -4.5], radius: 0.4, z_max: 4}
  - {center: [12.0, 4.6], radius: 0.45, z_max: 4}
