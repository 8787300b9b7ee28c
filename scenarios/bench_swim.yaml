description: >
  On the stand, swim mode (GPS elevation 0.1 m below the water), nothing in sight:
  the swimming body wave and legs, measured from the motor commands alone. As long as
  bench_swim_eyes: it is also the avoidance law's baseline there (the same controller
  seeing nothing at the same phase, row for row).
world: bench
duration_s: 6.5
sensors:
  gps: {z: -0.1}
  eyes: {left: 0.7, right: 0.7}
feeds: [swim_body_wave, swim_legs, obstacle_avoidance]
