/* Salamander controller: the coursework template in C (the handout's own language).
 *
 * There are two modes of locomotion, WALK and SWIM. This template manages the transition
 * between them (from the GPS elevation, as the Webots sample does) and sends your
 * target_angle values to the motors. You write the six TODO blocks, numbered in the
 * handout's order; TODO 6 (obstacle avoidance) sits at the top of the loop because the
 * offset must be known before the body angles are computed, but do it last, as the
 * handout does.
 *
 * Compiles and runs unchanged in Webots and in salamander-grader:
 *   salamander-grader check salamander.c
 * As shipped, the robot does not move.
 *
 * C's traps, which the handout's (double) guards against: CONTROL_STEP / 1000 is an
 * integer division (0), and so are i / L and 1 / (1 + b) when both sides are integers;
 * abs() is for ints (use fabs() on a double); `if (a = b)` assigns. */

#include <math.h>
#include <webots/distance_sensor.h>
#include <webots/gps.h>
#include <webots/motor.h>
#include <webots/robot.h>

/* -- constants ------------------------------------------------------------------------ */
#define CONTROL_STEP 32  /* ms, the time between two passes of the main loop */
#define FREQUENCY 1.4    /* Hz, the frequency f of the salamander's beating */
#define SWIM_AMPL 1.0    /* rad, the amplitude A of the swimming wave */
#define WALK_AMPL 0.6    /* rad, the amplitude of the walking bend */
#define L 5              /* the body length in segments: the wave spans i = 0..L */
#define b 1              /* the amplitude envelope parameter b */
#define WATER_LEVEL 0.0  /* m, world elevation of the water surface */

#define NUM_MOTORS 10 /* target_angle[0..5]: body, head to tail; [6..9]: legs */
enum { WALK, SWIM };

static const char *MOTOR_NAMES[NUM_MOTORS] = {
  "motor_1", "motor_2", "motor_3", "motor_4", "motor_5", "motor_6",
  "motor_leg_1", "motor_leg_2", "motor_leg_3", "motor_leg_4"};

int main() {
  WbDeviceTag motors[NUM_MOTORS];
  double min_motor_position[NUM_MOTORS];
  double max_motor_position[NUM_MOTORS];
  int i;

  wb_robot_init();

  /* -- devices ------------------------------------------------------------------------ */
  for (i = 0; i < NUM_MOTORS; i++) {
    motors[i] = wb_robot_get_device(MOTOR_NAMES[i]);
    min_motor_position[i] = wb_motor_get_min_position(motors[i]);
    max_motor_position[i] = wb_motor_get_max_position(motors[i]);
  }
  WbDeviceTag ds_left = wb_robot_get_device("ds_left");
  WbDeviceTag ds_right = wb_robot_get_device("ds_right");
  WbDeviceTag gps = wb_robot_get_device("gps");
  wb_distance_sensor_enable(ds_left, CONTROL_STEP);
  wb_distance_sensor_enable(ds_right, CONTROL_STEP);
  wb_gps_enable(gps, CONTROL_STEP);

  /* -- state -------------------------------------------------------------------------- */
  double target_angle[NUM_MOTORS] = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
  double phase = 0.0;        /* the variable phase: -2*pi*f*t */
  double spine_offset = 0.0; /* a bend added to the body to steer away from obstacles */
  int locomotion = WALK;

  while (wb_robot_step(CONTROL_STEP) != -1) {
    /* -- read the sensors ------------------------------------------------------------- */
    double eyeL_val = wb_distance_sensor_get_value(ds_left);  /* left eye, m (0.7: nothing) */
    double eyeR_val = wb_distance_sensor_get_value(ds_right); /* right eye, m */
    double elevation = wb_gps_get_values(gps)[2];             /* height of the head, m */

    /* TODO 6 (Obstacle Avoidance; do it last): compute spine_offset.
     * The salamander has two eyes and these give you a signal eyeL_val and eyeR_val.
     * Work out how to use these to get the salamander to bend in the correct way to
     * avoid the walls. HINT: Do not use if(...)'s. It's really quite simple. */
    (void)eyeL_val; /* (void): "not used yet", which keeps the compiler quiet; */
    (void)eyeR_val; /* remove these three lines once you use the three variables */
    (void)spine_offset;

    /* -- switch between WALK and SWIM (given) ------------------------------------------ */
    if (locomotion == SWIM && elevation > WATER_LEVEL - 0.003) {
      locomotion = WALK;
      phase = target_angle[6]; /* the legs carry on from where they are */
    } else if (locomotion == WALK && elevation < WATER_LEVEL - 0.015) {
      locomotion = SWIM;
      for (i = 6; i < NUM_MOTORS; i++) /* park the legs, pointing backwards */
        target_angle[i] = phase - fmod(phase, 2.0 * M_PI);
    }

    /* TODO 1: the phase update (-2*pi*f*t).
     * This corresponds to the variable phase: decrease it by
     * FREQUENCY * 2 * M_PI * (double)CONTROL_STEP / 1000.0 on every pass of the main loop
     * (the last term is the time interval between each pass of the main loop). */

    if (locomotion == SWIM) {
      for (i = 0; i < 6; i++) {
        /* TODO 2: the swimming body wave, target_angle[i] for the body (i = 0..5).
         * A travelling sine wave y(x, t) = A ((x/L + b)/(1 + b)) sin((2 pi / L) x - 2 pi f t):
         * (2 * M_PI / L) * i plays the role of (2 pi / L) x, phase is -2 pi f t,
         * use i in place of x and SWIM_AMPL for A, and add spine_offset. */
      }
      for (i = 6; i < NUM_MOTORS; i++) {
        /* TODO 3: the swimming legs, target_angle[i] for the legs (i = 6, 7, 8, 9).
         * They should rotate quickly then point backwards on each cycle of motion:
         * phase - fmod(phase, 2.0 * M_PI). */
      }
    } else {
      for (i = 0; i < 6; i++) {
        /* TODO 4: the walking body: just a bend, not a travelling wave.
         * target_angle[i] = WALK_AMPL * sin(phase) + spine_offset; */
      }
      /* TODO 5: the walking legs. They will all rotate, but there will be some phase
       * difference between them; use phase:
       * target_angle[6] = ...;
       * target_angle[7] = ...;
       * target_angle[8] = ...;
       * target_angle[9] = ...; */
    }

    /* -- send target_angle to the motors, clamped to their limits (given) --------------- */
    for (i = 0; i < NUM_MOTORS; i++) {
      double angle = target_angle[i];
      double low = min_motor_position[i], high = max_motor_position[i];
      if (low != high) /* a motor reporting (0, 0) has no limits (the legs) */
        angle = angle < low ? low : angle > high ? high : angle; /* the Webots sample's clamp */
      wb_motor_set_position(motors[i], angle);
    }
  }

  wb_robot_cleanup();
  return 0;
}
