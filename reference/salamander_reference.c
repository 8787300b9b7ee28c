/* Salamander controller: the reference solution in C (instructors and CI only; never
 * shipped). reference/salamander_reference.py translated line by line: the two send
 * bit-identical targets (a test checks it), so every formula is written in the same
 * order of operations as the Python one. */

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

    /* TODO 6 (Obstacle Avoidance): an obstacle on the left makes eyeL_val small, the
     * offset positive, and the robot bends away to the right. */
    spine_offset = eyeR_val - eyeL_val;

    /* -- switch between WALK and SWIM (given) ------------------------------------------ */
    if (locomotion == SWIM && elevation > WATER_LEVEL - 0.003) {
      locomotion = WALK;
      phase = target_angle[6]; /* the legs carry on from where they are */
    } else if (locomotion == WALK && elevation < WATER_LEVEL - 0.015) {
      locomotion = SWIM;
      for (i = 6; i < NUM_MOTORS; i++) /* park the legs, pointing backwards */
        target_angle[i] = phase - fmod(phase, 2.0 * M_PI);
    }

    /* TODO 1: the phase update (-2*pi*f*t). */
    phase -= FREQUENCY * 2 * M_PI * (double)CONTROL_STEP / 1000.0;

    if (locomotion == SWIM) {
      for (i = 0; i < 6; i++) {
        /* TODO 2: the swimming body wave. */
        target_angle[i] =
          SWIM_AMPL * (((double)i / L + b) / (1 + b)) * sin(2 * M_PI * i / L + phase)
          + spine_offset;
      }
      for (i = 6; i < NUM_MOTORS; i++) {
        /* TODO 3: the swimming legs. */
        target_angle[i] = phase - fmod(phase, 2.0 * M_PI);
      }
    } else {
      for (i = 0; i < 6; i++) {
        /* TODO 4: the walking body. */
        target_angle[i] = WALK_AMPL * sin(phase) + spine_offset;
      }
      /* TODO 5: the walking legs: diagonal pairs in phase (a trot). */
      target_angle[6] = phase;
      target_angle[7] = phase + M_PI;
      target_angle[8] = phase + M_PI;
      target_angle[9] = phase;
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
