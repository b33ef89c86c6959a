# Every fault of this folder at once, each at its level there.
loop:
  disturbance_force_std_n: 0.3
perception:
  camera:
    frame_loss: 0.1
faults:
  estimate:
    position_noise_m: 0.02
    velocity_noise_mps: 0.05
    attitude_noise_deg: 0.5
  odometry:
    drift_per_m: 0.01
  camera:
    latency_s: 0.05
  planner:
    latency_s: 0.02
  motor:
    index: 1
    thrust_factor: 0.8
    at_s: 8
  wind:
    speed_mps: 2
    direction_deg: 90
