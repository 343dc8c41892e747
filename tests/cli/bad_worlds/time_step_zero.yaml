physics: {time_step: 0}
