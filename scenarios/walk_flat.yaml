description: >
  Flat land facing +x, the six body joints held straight by the fixture (hold_body:
  always): the legs alone must walk the robot forward, upright. The handout's walking
  body (the same bend on all six joints) curls the robot into a C and makes walking on
  land chaotic (equal controllers would get different speeds), so the body is judged on
  the bench (walk_body) and the legs here.
world: walk_flat
duration_s: 6.0
hold_body: always
feeds: [walk_legs]
