# State-estimation noise like a good visual-inertial odometry: 2 cm, 0.05 m/s, 0.5 deg (std per
# axis, correlated over 0.2 s). The controller, the safety checks and the map's camera pose get
# the estimate.
faults:
  estimate:
    position_noise_m: 0.02
    velocity_noise_mps: 0.05
    attitude_noise_deg: 0.5
