physics:
  time_step: 0.5
