description: "Swimming toward a long wall at 45 degrees from about 1 m away; turn away, never touch it."
world: swim_wall
duration_s: 10.0
feeds: [obstacle_avoidance]
