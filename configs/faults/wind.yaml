# A steady 2 m/s crosswind (towards +y, across the forests' x axis) and 0.3 N gusts.
loop:
  disturbance_force_std_n: 0.3
faults:
  wind:
    speed_mps: 2
    direction_deg: 90
