description: "Deep open water, no wall in sight: the body wave must push the robot forward."
world: swim_open_water
duration_s: 6.0
feeds: [swim_body_wave]
