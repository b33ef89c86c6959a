# 20 ms from a planner update to its plan taking effect (the planner busy meanwhile).
faults:
  planner:
    latency_s: 0.02
