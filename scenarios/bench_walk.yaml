description: >
  On the stand, walk mode (GPS elevation 0.1 m above the water), nothing in sight:
  the walking body and legs, measured from the motor commands alone.
world: bench
duration_s: 3.0
sensors:
  gps: {z: 0.1}
  eyes: {left: 0.7, right: 0.7}
feeds: [walk_body, walk_legs, obstacle_avoidance]
