description: "Walking toward a long wall at 45 degrees from about 1 m away; turn away, never touch it."
world: walk_wall
duration_s: 12.0
feeds: [obstacle_avoidance]
