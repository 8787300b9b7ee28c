# The salamander assignment: the handout's constants, the six tasks, their points and
# tolerances. Instructors: change values here (or put an assignment.yaml next to a
# hidden scenario set given with --scenarios DIR). Unknown keys are errors.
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

grading:
  settle_s: 0.5             # skipped at the start of each run (mode switch, transients)
  whole_share: 0.5          # share of a task's points given only when all its components pass
  no_motion_rad: 0.02       # commands moving less than this (RMS) count as no motion

tasks:
  swim_body_wave:
    title: "Swimming: body wave"
    points: 25
    prerequisites: []
    weights: {match: 1, frequency: 1, direction: 1, wavelength: 1, amplitude: 1,
              envelope: 1, swims_forward: 1}
    tolerances:
      frequency_rel: 0.10
      amplitude_rel: 0.20
      envelope_abs: 0.12
      lag_deg: 12
      match_nrmse: 0.25
      min_swim_speed_bl_s: 0.10   # the reference swims 0.22; at the edge of the amplitude and frequency tolerances 0.14

  swim_legs:
    title: "Swimming: legs"
    points: 10
    prerequisites: []
    weights: {parked: 3, angle: 5, turns: 2}
    tolerances:
      park_fraction: 0.9
      park_angle_rad: 0.35
      turns_per_cycle_tol: 0.25

  walk_body:
    title: "Walking: body"
    points: 15
    prerequisites: []
    weights: {match: 1, frequency: 1, in_phase: 1, amplitude: 1}
    tolerances:
      frequency_rel: 0.10
      amplitude_rel: 0.20
      phase_deg: 20
      match_nrmse: 0.25

  walk_legs:
    title: "Walking: legs"
    points: 20
    prerequisites: []
    weights: {rotating: 1, direction: 1, frequency: 1, gait: 1, walks_forward: 1, upright: 1}
    tolerances:
      frequency_rel: 0.10
      gait_phase_deg: 30
      min_walk_speed_bl_s: 0.07   # walk_flat, body held straight: the reference's legs make ~0.14
      min_up_z: 0.3
    # leg phases relative to motor_leg_1 (degrees) for motor_leg_1..4 (FL, FR, HL, HR)
    gaits:
      trot: [0, 180, 180, 0]
      lateral_sequence_walk: [0, 180, 270, 90]

  obstacle_avoidance:
    title: "Obstacle avoidance"
    points: 20
    prerequisites: [swim_body_wave, walk_body, walk_legs]
    # world_avoids_walls: swim_wall and swim_pool (swimming is deterministic).
    # walking_avoids_walls: walk_wall, reported but 0 points by default: walking with the
    # handout's C-shaped body is chaotic, so touching the wall or not is chance there.
    weights: {zero_when_clear: 1, turns_away: 1, grows_with_nearness: 1, all_joints: 1,
              world_avoids_walls: 1, walking_avoids_walls: 0}
    tolerances:
      clear_offset_rad: 0.05
      min_response_rad: 0.05
      growth_min_rad: 0.03
      joint_ratio_min: 0.6
      bang_bang_ratio: 0.85
      max_wall_contacts: 0
    bang_bang_penalty: 0      # points taken for an if-based (bang-bang) response; advisory only by default

  amphibious_course:
    title: "Amphibious course"
    points: 10
    prerequisites: [swim_body_wave, swim_legs, walk_body, walk_legs, obstacle_avoidance]
    # switch_elevation, legs_parked_at_switch, phase_handover: bench_mode_switch;
    # the others: webots_world
    weights: {switch_elevation: 1, legs_parked_at_switch: 1, phase_handover: 1,
              reached_water: 1, mode_transition: 1, swims_on: 1, avoids_walls: 1}
    tolerances:
      switch_rows: 2            # control steps a switch may come early or late
      mode_feature_rad: 0.05    # legs/body equal within this to tell the mode from commands
      park_angle_rad: 0.35      # parked legs' distance from backward (0 mod 2*pi)
      handover_jump_rad: 0.2    # jump of target_angle[6] at SWIM -> WALK beyond one step of phase
      reach_water_within_s: 15  # webots_world from the slope; the reference needs ~7.5 s
      min_swim_s: 4
      min_swim_distance_m: 0.5
      max_wall_contacts: 0
