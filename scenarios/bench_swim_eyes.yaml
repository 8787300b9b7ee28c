description: >
  On the stand, swim mode, scripted eyes: an obstacle on the left coming nearer
  (0.5, 0.3, 0.1 m), then on the right: the spine offset must turn away and grow.
world: bench
duration_s: 6.5
sensors:
  gps: {z: -0.1}
  eyes:
    left: {steps: [[0, 0.7], [0.5, 0.5], [1.5, 0.3], [2.5, 0.1], [3.5, 0.7]]}
    right: {steps: [[0, 0.7], [3.5, 0.5], [4.5, 0.3], [5.5, 0.1]]}
feeds: [obstacle_avoidance]
