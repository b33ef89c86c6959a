# One depth frame in ten lost whole (a dropped USB frame, a stalled driver).
perception:
  camera:
    frame_loss: 0.1
