physics: {time_step: 0.01, velocity_iterations: 2.5}
