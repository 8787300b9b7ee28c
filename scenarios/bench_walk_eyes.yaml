description: >
  On the stand, walk mode, scripted eyes: an obstacle at 0.3 m on the left, then on
  the right: the walking body must bend away too.
world: bench
duration_s: 2.5
sensors:
  gps: {z: 0.1}
  eyes:
    left: {steps: [[0, 0.7], [0.5, 0.3], [1.5, 0.7]]}
    right: {steps: [[0, 0.7], [1.5, 0.3]]}
feeds: [obstacle_avoidance]
