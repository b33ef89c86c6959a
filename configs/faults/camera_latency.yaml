# 50 ms from a depth frame's capture to its integration into the map.
faults:
  camera:
    latency_s: 0.05
