# The default world: a hand-made forest. A clearing around the start (room for the figure-8
# reference, 6 m x 2 m at 1.2 m altitude), then pillars, a ring and a gate along a lane that the
# waypoints thread, a pillar blocking the lane at x = 13.5 m, and a boundary wall.
name: default
ground: true
bounds: {min: [-5, -7.5, 0], max: [26, 7.5, 3.5]}
time_limit_s: 120
start: {position: [0, 0, 0], yaw_deg: 0}
waypoints:
  - [10, 0, 1.2]      # through the ring
  - [13.5, 1.6, 1.2]  # around the blocking pillar
  - [17, 0, 1.2]      # through the gate
goal: [22, 0, 1.2]
cylinders:
  - {center: [5.5, 1.6], radius: 0.3, z_max: 4}
  - {center: [6.2, -1.7], radius: 0.35, z_max: 4}
  - {center: [7.4, 2.6], radius: 0.4, z_max: 4}
  - {center: [8.0, -1.3], radius: 0.25, z_max: 4}
  - {center: [8.9, 1.5], radius: 0.3, z_max: 4}
  - {center: [9.3, -2.8], radius: 0.45, z_max: 4}
  - {center: [11.0, -1.2], radius: 0.3, z_max: 4}
  - {center: [11.8, 2.4], radius: 0.35, z_max: 4}
  - {center: [12.6, -0.9], radius: 0.3, z_max: 4}
  - {center: [13.5, 0.0], radius: 0.4, z_max: 4}
  - {center: [14.2, 3.3], radius: 0.3, z_max: 4}
  - {center: [14.8, -1.4], radius: 0.35, z_max: 4}
  - {center: [15.6, 1.9], radius: 0.3, z_max: 4}
  - {center: [16.2, -2.2], radius: 0.4, z_max: 4}
  - {center: [18.3, 1.3], radius: 0.3, z_max: 4}
  - {center: [19.0, -1.6], radius: 0.45, z_max: 4}
  - {center: [20.2, 2.2], radius: 0.35, z_max: 4}
  - {center: [20.8, -1.3], radius: 0.25, z_max: 4}
  - {center: [23.5, 1.8], radius: 0.3, z_max: 4}
  - {center: [6.0, -5.0], radius: 0.4, z_max: 4}
  - {center: [7.0, -3.8], radius: 0.3, z_max: 4}
  - {center: [8.5, 5.2], radius: 0.35, z_max: 4}
  - {center: [10.5, -5.5], radius: 0.3, z_max: 4}
  - {center: [11.5, 4.0], radius: 0.5, z_max: 4}
  - {center: [12.5, 5.5], radius: 0.45, z_max: 4}
  - {center: [15.0, -6.0], radius: 0.3, z_max: 4}
  - {center: [17.5, 5.0], radius: 0.3, z_max: 4}
  - {center: [17.8, -3.8], radius: 0.35, z_max: 4}
  - {center: [19.5, -5.5], radius: 0.4, z_max: 4}
  - {center: [21.5, -3.5], radius: 0.4, z_max: 4}
  - {center: [22.0, 5.5], radius: 0.3, z_max: 4}
rings:
  - {center: [10, 0, 1.2], radius: 0.9, thickness: 0.06, yaw_deg: 0}
  - {center: [19.5, 4.2, 1.3], radius: 0.9, thickness: 0.06, yaw_deg: 30}
gates:
  - {center: [17, 0, 1.2], width: 1.4, height: 1.4, bar: 0.08, yaw_deg: 0}
boxes:
  - {center: [24.5, -4, 0.75], size: [1.5, 1.5, 1.5], yaw_deg: 20}
spheres:
  - {center: [14, -4.5, 2.0], radius: 0.5}
walls:
  - {from: [3, -7], to: [25, -7], height: 2.0, thickness: 0.2}
