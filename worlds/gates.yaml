# A slalom through three gates and a ring, threaded by the waypoints.
name: gates
ground: true
bounds: {min: [-3, -6, 0], max: [20, 6, 4]}
start: {position: [0, 0, 0]}
waypoints:
  - [4, 1.5, 1.2]
  - [8, -1.5, 1.6]
  - [12, 1.5, 1.2]
  - [15, 0.5, 1.3]
goal: [18, 0, 1.2]
gates:
  - {center: [4, 1.5, 1.2], width: 1.2, height: 1.2, yaw_deg: 0}
  - {center: [8, -1.5, 1.6], width: 1.2, height: 1.2, yaw_deg: 0}
  - {center: [12, 1.5, 1.2], width: 1.2, height: 1.2, yaw_deg: 0}
rings:
  - {center: [15, 0.5, 1.3], radius: 0.8, thickness: 0.05, yaw_deg: 0}
