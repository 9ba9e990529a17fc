twintag: [1, 2]
min_particles: 1e99
