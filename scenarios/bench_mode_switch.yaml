description: >
  On the stand, eyes clear, the GPS elevation scripted to sink from +0.05 m to -0.03 m
  (walk -> swim as it passes WATER_LEVEL - 0.015) and later rise back to +0.02 m
  (swim -> walk as it passes WATER_LEVEL - 0.003): the mode switch, its hysteresis,
  the legs parked at the switch and the phase handed over to the walking legs, from the
  motor commands alone.
world: bench
duration_s: 7.5
sensors:
  gps: {z: {linear: [[0, 0.05], [3.0, -0.03], [4.5, -0.03], [7.0, 0.02]]}}
  eyes: {left: 0.7, right: 0.7}
feeds: [amphibious_course]
