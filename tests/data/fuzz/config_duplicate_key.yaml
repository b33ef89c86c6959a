loop:
  extra_time_s: 5
  extra_time_s: 6
