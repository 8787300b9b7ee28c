description: >
  The Webots sample world, started on the slope (x = -3.0, y = -1.5, facing up the
  pool, +y): walk down to the water, switch to swimming, swim on avoiding the islands
  and the walls. While the GPS rule says walk, the fixture holds the six body joints
  straight (hold_body: walking): walking with the handout's C-shaped body is chaotic,
  and a course that equal controllers pass or fail by chance would be unfair. The run
  ends (20 s) before the robot can reach the far wall; the reference reaches the water
  in about 7.5 s.
world: webots_world
duration_s: 20.0
hold_body: walking
start:
  position: [-3.0, -1.5, 0.180]   # on the slope: z = -0.25*y/2.86 + 0.049
  yaw_deg: 90
  pitch_deg: 5.0                  # along the slope (5 deg down toward the pool)
feeds: [amphibious_course]
