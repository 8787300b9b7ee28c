description: >
  The Webots sample world: walk down the slope to the water, switch to swimming,
  swim on avoiding the islands and the walls.
world: webots_world
duration_s: 45.0
feeds: [amphibious_course]
