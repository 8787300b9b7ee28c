description: "Flat land facing +x: the gait must walk the robot forward, upright."
world: walk_flat
duration_s: 6.0
feeds: [walk_legs]
