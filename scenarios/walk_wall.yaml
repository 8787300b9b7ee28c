description: >
  Walking toward a long wall at 45 degrees from about 1 m away, body free: turn away,
  never touch it. Reported (path, contacts, an advisory note on contact) but worth no
  points by default (obstacle_avoidance weight walking_avoids_walls: 0): walking with
  the handout's C-shaped body is chaotic, so whether the robot reaches or misses the
  wall is chance. The avoidance law in walk mode is judged on the bench
  (bench_walk_eyes), where it is deterministic.
world: walk_wall
duration_s: 12.0
feeds: [obstacle_avoidance]
