# The salamander assignment: the handout's constants and the six tasks graded.
# Everything else (points, weights, tolerances, prerequisites, each task's options) has
# its default in its task's module (the SPEC in grader/tasks/<task>.py), declared once
# with its meaning; this file holds only what an instructor sets or overrides, e.g.:
#
#   tasks:
#     walk_legs:
#       required_gaits: [trot]              # accept the trot only
#       tolerances: {min_walk_speed_bl_s: 0.1}
#     obstacle_avoidance:
#       bang_bang_penalty: 2                # take 2 points for an if-based response
#
# Put an assignment.yaml next to a hidden scenario set given with --scenarios DIR to
# use it instead. Unknown keys are errors. See docs/grading.md.
description: Salamander locomotion coursework (handout CBPrice 19-11-20), Webots sample port.

constants:
  CONTROL_STEP: 32          # ms per pass of the main loop
  FREQUENCY: 1.4            # Hz
  SWIM_AMPL: 1.0            # rad
  WALK_AMPL: 0.6            # rad
  L: 5                      # body length in joint indices: wave term (2*pi/L)*i
  b: 1                      # envelope (i/L + b)/(1 + b)
  WATER_LEVEL: 0.0          # m
  WALK_BODY_PROFILE: [1, 1, 1, 1, 1, 1]   # walk body: WALK_AMPL*profile[i]*sin(phase)

# the tasks graded, in the handout's order (each with its defaults)
tasks:
  swim_body_wave: {}
  swim_legs: {}
  walk_body: {}
  walk_legs: {}
  obstacle_avoidance: {}
  amphibious_course: {}
