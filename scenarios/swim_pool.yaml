description: "A walled pool; swim around inside it without touching a wall."
world: swim_pool
duration_s: 15.0
feeds: [obstacle_avoidance]
