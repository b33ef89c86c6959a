# Odometry drift: the position estimate strays by 1 % of the distance flown (a slowly wandering
# direction), so the map is misregistered as the flight goes on.
faults:
  odometry:
    drift_per_m: 0.01
