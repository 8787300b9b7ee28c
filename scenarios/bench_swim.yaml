description: >
  On the stand, swim mode (GPS elevation 0.1 m below the water), nothing in sight:
  the swimming body wave and legs, measured from the motor commands alone.
world: bench
duration_s: 3.0
sensors:
  gps: {z: -0.1}
  eyes: {left: 0.7, right: 0.7}
feeds: [swim_body_wave, swim_legs, obstacle_avoidance]
