/* salamander-grader's implementation of the Webots C API for the salamander's devices:
 * the same rules as the Python `controller` module (grader/sandbox/webots/controller.py,
 * whose docstrings cite Webots' sources): the 4 ms basic time step, wb_robot_step(0)
 * without time passing, a step lasting the first multiple of 4 ms at or after its
 * duration (the grader rounds), an unknown device -> Webots' message and tag 0, a NaN
 * position or velocity ignored with Webots' message (and told to the grader: a finding),
 * INFINITY as velocity control, a finite target beyond the limits clamped by the grader
 * with the simulator's "too big requested position" warning (bounded, and told to the
 * grader), sensors NaN before their first sample, refreshed every sampling period rounded
 * up to the basic step from the time of enable (WbSensor), and Webots' error on every
 * read of a disabled one (the keyboard too). Our own code over the grader's pipes (grader_wire.c);
 * it shares no code with Webots. */

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <webots/device.h>
#include <webots/distance_sensor.h>
#include <webots/gps.h>
#include <webots/keyboard.h>
#include <webots/motor.h>
#include <webots/robot.h>

#include "grader_crash.h"
#include "grader_wire.h"

/* device tags: 0 is "no device", as in Webots */
enum { TAG_FIRST_MOTOR = 1, TAG_DS_LEFT = 11, TAG_DS_RIGHT = 12, TAG_GPS = 13, N_DEVICES = 13 };

static const char *const DEVICE_NAMES[N_DEVICES] = {
  "motor_1", "motor_2", "motor_3", "motor_4", "motor_5", "motor_6",
  "motor_leg_1", "motor_leg_2", "motor_leg_3", "motor_leg_4", "ds_left", "ds_right", "gps"};
/* wb_robot_get_device_by_index(): the proto's order, depth first (as controller.py's
 * PROTO_DEVICE_ORDER): gps, ds_left, ds_right, motor_leg_1, motor_leg_2, motor_1..3,
 * motor_leg_3, motor_leg_4, motor_4..6 */
static const WbDeviceTag PROTO_ORDER[N_DEVICES] = {13, 11, 12, 7, 8, 1, 2, 3, 9, 10, 4, 5, 6};
#define MAX_NAN_NOTES 5
#define MAX_TORQUE 100.0 /* Salamander.proto: maxTorque 100 on every motor */

/* Webots prints "too big requested position" on every step that sends a target beyond
 * the limits: the first few of a run are shown, then one line (as controller.py) */
#define MAX_LIMIT_WARNINGS 10

typedef struct {
  int period_ms; /* 0: disabled */
  int every_ms;  /* the period rounded up to the basic time step (WbSensor) */
  long long next_ms;
} Sampling;

static int initialized = 0;
static GraderHello hello;
static double now_s = 0.0;
static long long now_ms = 0;
static double targets[GRADER_N_MOTORS];
static double velocities[GRADER_N_MOTORS];
static Sampling sampling[N_DEVICES + 1];
static double ds_values[2] = {NAN, NAN};
static double gps_values[3] = {NAN, NAN, NAN};
static double gps_speed[3] = {NAN, NAN, NAN};
static int keyboard_period = 0;
static long long last_step_ms = 0;
static int pending_ms = 0; /* a wb_robot_step_begin() awaiting its wb_robot_step_end() */
static int nan_notes = 0;
static int beyond_limits[GRADER_N_MOTORS]; /* set beyond the limits since the last step */
static int any_beyond_limits = 0;
static int limit_noted[GRADER_N_MOTORS];
static int limit_warnings = 0;

static void note_nan(const char *what, int motor) {
  if (++nan_notes > MAX_NAN_NOTES)
    return;
  char note[200];
  int n = snprintf(note, sizeof note, "ignored NaN: %s(%s, NAN)", what, DEVICE_NAMES[motor]);
  grader_wire_text(GRADER_TEXT_NOTE, note, n > 0 ? (size_t)n : 0);
}

static void report_exit(void) {
  fflush(NULL);
  static const char text[] = "{\"kind\": \"c_exit\"}";
  grader_wire_text(GRADER_TEXT_EXIT, text, sizeof text - 1);
}

int wb_robot_init() {
  if (initialized)
    return 1;
  if (grader_wire_open(&hello) != 0) {
    fprintf(stderr, "This program was built against salamander-grader's stand-in for the Webots "
                    "library; run it with `salamander-grader run FILE.c --scenario NAME`.\n");
    exit(1);
  }
  initialized = 1;
  /* the log is a file: line-buffer it, so that what was printed is kept whatever happens */
  setvbuf(stdout, NULL, _IOLBF, 0);
  setvbuf(stderr, NULL, _IONBF, 0);
  for (int i = 0; i < GRADER_N_MOTORS; i++) {
    targets[i] = 0.0;
    velocities[i] = hello.max_velocity[i]; /* motor.c: velocity = max_velocity */
  }
  srand((unsigned int)hello.seed);
  grader_crash_install();
  atexit(report_exit);
  return 1;
}

static int check_init(const char *function) {
  if (!initialized) {
    fprintf(stderr, "Error: %s() called before wb_robot_init().\n", function);
    return 0;
  }
  return 1;
}

static int motor_index(WbDeviceTag tag, const char *function) {
  if (tag >= TAG_FIRST_MOTOR && tag < TAG_FIRST_MOTOR + GRADER_N_MOTORS)
    return tag - TAG_FIRST_MOTOR;
  fprintf(stderr, "Error: %s(): invalid device tag.\n", function);
  return -1;
}

/* Whether a refresh fell in the step that ended now (WbSensor: at the first basic step at
 * which the period has elapsed since the last refresh), and book it. */
static int refresh_due(int tag) {
  Sampling *s = &sampling[tag];
  if (s->period_ms > 0 && now_ms >= s->next_ms) {
    s->next_ms += ((now_ms - s->next_ms) / s->every_ms + 1) * s->every_ms;
    return 1;
  }
  return 0;
}

/* For the step about to be sent: how many basic steps before its end each sensor's last
 * refresh in it falls (WbSensor samples at that basic step; 0: at the end, or none). */
static void sample_offsets(unsigned int duration, unsigned short offsets[3]) {
  static const int tags[3] = {TAG_DS_LEFT, TAG_DS_RIGHT, TAG_GPS};
  long long basic = hello.basic_time_step_ms >= 1.0 ? (long long)hello.basic_time_step_ms : 4;
  long long end = now_ms + ((long long)duration + basic - 1) / basic * basic;
  for (int i = 0; i < 3; i++) {
    const Sampling *s = &sampling[tags[i]];
    offsets[i] = 0;
    if (s->period_ms > 0 && end >= s->next_ms)
      offsets[i] = (unsigned short)(((end - s->next_ms) % s->every_ms) / basic);
  }
}

/* The readings at the end of a step: the clock and the sensors that are due. Returns
 * what Webots returns: by how much the previous step outlasted this duration, >= 0. */
static int arrived(int duration) {
  GraderReadings r;
  if (grader_wire_read_readings(&r) != 0)
    return -1;
  long long ms = llround(r.time_s * 1000.0);
  long long delay = last_step_ms - duration;
  last_step_ms = ms - now_ms;
  now_s = r.time_s;
  now_ms = ms;
  if (refresh_due(TAG_DS_LEFT))
    ds_values[0] = r.ds_left;
  if (refresh_due(TAG_DS_RIGHT))
    ds_values[1] = r.ds_right;
  if (refresh_due(TAG_GPS)) {
    memcpy(gps_values, r.gps, sizeof gps_values);
    memcpy(gps_speed, r.gps_velocity, sizeof gps_speed);
  }
  return delay > 0 ? (int)delay : 0;
}

static int beyond(int i, double value) {
  return hello.min_position[i] != hello.max_position[i] && !isinf(value) &&
         (value > hello.max_position[i] || value < hello.min_position[i]);
}

/* WbMotor::setTargetPosition for the targets this step sends: clamped (by the grader),
 * warned once per step and motor, the first MAX_LIMIT_WARNINGS of the run shown; the first
 * of each motor is told to the grader. A target set back within the limits before the
 * step is not sent beyond them (motor.c sends the step's last target). */
static void warn_clamped(void) {
  any_beyond_limits = 0;
  for (int i = 0; i < GRADER_N_MOTORS; i++) {
    if (!beyond_limits[i])
      continue;
    beyond_limits[i] = 0;
    double value = targets[i];
    if (!beyond(i, value))
      continue;
    char text[160];
    if (value > hello.max_position[i])
      snprintf(text, sizeof text, "too big requested position: %g > %g", value, hello.max_position[i]);
    else
      snprintf(text, sizeof text, "too low requested position: %g < %g", value, hello.min_position[i]);
    if (!limit_noted[i]) {
      limit_noted[i] = 1;
      char note[300];
      int n = snprintf(note, sizeof note, "clamped position: wb_motor_set_position(%s, %g): %s",
                       DEVICE_NAMES[i], value, text);
      grader_wire_text(GRADER_TEXT_NOTE, note, n > 0 ? (size_t)n : 0);
    }
    if (++limit_warnings > MAX_LIMIT_WARNINGS)
      continue;
    fprintf(stderr, "WARNING: %s: %s\n", DEVICE_NAMES[i], text); /* WbNode::warn, WbLog */
    if (limit_warnings == MAX_LIMIT_WARNINGS)
      fprintf(stderr, "(salamander-grader: Webots prints this warning on every step that sends a "
                      "target beyond the joint's limits; the next ones are not shown)\n");
  }
}

int wb_robot_step_begin(int duration) {
  if (!check_init("wb_robot_step_begin"))
    return -1;
  if (duration == 0) /* an immediate request in Webots: no time passes */
    return grader_wire_over() ? -1 : 0;
  fflush(stdout);
  if (any_beyond_limits)
    warn_clamped();
  /* a negative duration goes as Webots' library sends it: an unsigned 32-bit number */
  unsigned int asked = (unsigned int)duration;
  unsigned short offsets[3];
  sample_offsets(asked, offsets);
  if (grader_wire_send_step(targets, velocities, asked, offsets) != 0)
    return -1;
  pending_ms = duration;
  return 0;
}

int wb_robot_step_end() {
  if (!pending_ms)
    return grader_wire_over() ? -1 : 0;
  int duration = pending_ms;
  pending_ms = 0;
  return arrived(duration);
}

int wb_robot_step(int duration) {
  if (!check_init("wb_robot_step"))
    return -1;
  if (duration == 0)
    return grader_wire_over() ? -1 : 0;
  if (wb_robot_step_begin(duration) != 0)
    return -1;
  return wb_robot_step_end();
}

void wb_robot_cleanup() {
  fflush(NULL);
}

double wb_robot_get_time() {
  return now_s;
}

double wb_robot_get_basic_time_step() {
  return initialized ? hello.basic_time_step_ms : 0.0;
}

const char *wb_robot_get_name() {
  return "Salamander";
}

const char *wb_robot_get_model() {
  return "";
}

static char custom_data[4096];

const char *wb_robot_get_custom_data() {
  return custom_data;
}

void wb_robot_set_custom_data(const char *data) {
  snprintf(custom_data, sizeof custom_data, "%s", data ? data : "");
}

WbRobotMode wb_robot_get_mode() {
  return WB_MODE_SIMULATION;
}

bool wb_robot_get_synchronization() {
  return true;
}

bool wb_robot_get_supervisor() {
  return false;
}

WbNodeType wb_robot_get_type() {
  return WB_NODE_ROBOT;
}

WbDeviceTag wb_robot_get_device(const char *name) {
  if (!check_init("wb_robot_get_device"))
    return 0;
  for (int i = 0; name != NULL && i < N_DEVICES; i++)
    if (strcmp(name, DEVICE_NAMES[i]) == 0)
      return (WbDeviceTag)(i + 1);
  fprintf(stderr, "Device \"%s\" was not found on robot \"Salamander\"\n", name ? name : "(null)");
  char note[400];
  int n = snprintf(note, sizeof note,
                   "Device \"%.200s\" was not found on robot \"Salamander\" (wb_robot_get_device() "
                   "returned 0; its devices: motor_1, ..., motor_6, motor_leg_1, ..., motor_leg_4, "
                   "ds_left, ds_right, gps)", name ? name : "(null)");
  grader_wire_text(GRADER_TEXT_NOTE, note, n > 0 ? (size_t)n : 0);
  return 0;
}

int wb_robot_get_number_of_devices() {
  return N_DEVICES;
}

WbDeviceTag wb_robot_get_device_by_index(int index) {
  if (index < 0 || index >= N_DEVICES) {
    fprintf(stderr, "Error: The index of wb_robot_get_device_by_index() is out of the bounds.\n");
    return 0;
  }
  return PROTO_ORDER[index];
}

/* -- devices ------------------------------------------------------------------------ */
const char *wb_device_get_name(WbDeviceTag tag) {
  if (tag >= 1 && tag <= N_DEVICES)
    return DEVICE_NAMES[tag - 1];
  fprintf(stderr, "Error: wb_device_get_name(): invalid device tag.\n");
  return NULL;
}

const char *wb_device_get_model(WbDeviceTag tag) {
  return (tag >= 1 && tag <= N_DEVICES) ? "" : NULL;
}

WbNodeType wb_device_get_node_type(WbDeviceTag tag) {
  if (tag >= TAG_FIRST_MOTOR && tag < TAG_FIRST_MOTOR + GRADER_N_MOTORS)
    return WB_NODE_ROTATIONAL_MOTOR;
  if (tag == TAG_DS_LEFT || tag == TAG_DS_RIGHT)
    return WB_NODE_DISTANCE_SENSOR;
  if (tag == TAG_GPS)
    return WB_NODE_GPS;
  return WB_NODE_NO_NODE;
}

WbNodeType wb_device_get_type(WbDeviceTag tag) {
  return wb_device_get_node_type(tag);
}

/* -- motors ------------------------------------------------------------------------- */
void wb_motor_set_position(WbDeviceTag tag, double position) {
  int i = motor_index(tag, "wb_motor_set_position");
  if (i < 0)
    return;
  if (isnan(position)) { /* Webots refuses it with this message and keeps the previous target */
    fprintf(stderr, "Error: wb_motor_set_position() called with an invalid 'position' argument (NaN).\n");
    note_nan("wb_motor_set_position", i);
    return;
  }
  targets[i] = position; /* INFINITY: velocity control; beyond the limits: clamped */
  if (beyond(i, position)) {
    beyond_limits[i] = 1;
    any_beyond_limits = 1;
  }
}

void wb_motor_set_velocity(WbDeviceTag tag, double velocity) {
  int i = motor_index(tag, "wb_motor_set_velocity");
  if (i < 0)
    return;
  if (isnan(velocity)) { /* motor.c's message, word for word */
    fprintf(stderr, "Error: wb_motor_set_velocity() called with an invalid 'velocity' argument.(NaN)\n");
    note_nan("wb_motor_set_velocity", i);
    return;
  }
  if (velocity < 0.0 && !isinf(targets[i])) {
    fprintf(stderr, "Error: wb_motor_set_velocity() called with negative 'velocity' argument in "
                    "position control mode (%g).\n", targets[i]);
    return;
  }
  if (fabs(velocity) > hello.max_velocity[i]) /* the simulator caps it (WbMotor::setVelocity) */
    fprintf(stderr, "WARNING: %s: The requested velocity %g exceeds 'maxVelocity' = %g.\n",
            DEVICE_NAMES[i], velocity, hello.max_velocity[i]);
  velocities[i] = velocity;
}

double wb_motor_get_target_position(WbDeviceTag tag) {
  int i = motor_index(tag, "wb_motor_get_target_position");
  return i < 0 ? NAN : targets[i];
}

double wb_motor_get_min_position(WbDeviceTag tag) {
  int i = motor_index(tag, "wb_motor_get_min_position");
  return i < 0 ? NAN : hello.min_position[i];
}

double wb_motor_get_max_position(WbDeviceTag tag) {
  int i = motor_index(tag, "wb_motor_get_max_position");
  return i < 0 ? NAN : hello.max_position[i];
}

double wb_motor_get_velocity(WbDeviceTag tag) {
  int i = motor_index(tag, "wb_motor_get_velocity");
  return i < 0 ? NAN : velocities[i];
}

double wb_motor_get_max_velocity(WbDeviceTag tag) {
  int i = motor_index(tag, "wb_motor_get_max_velocity");
  return i < 0 ? NAN : hello.max_velocity[i];
}

double wb_motor_get_acceleration(WbDeviceTag tag) {
  return motor_index(tag, "wb_motor_get_acceleration") < 0 ? NAN : -1.0; /* -1: unlimited */
}

double wb_motor_get_max_torque(WbDeviceTag tag) {
  return motor_index(tag, "wb_motor_get_max_torque") < 0 ? NAN : MAX_TORQUE;
}

double wb_motor_get_available_torque(WbDeviceTag tag) {
  return motor_index(tag, "wb_motor_get_available_torque") < 0 ? NAN : MAX_TORQUE;
}

double wb_motor_get_multiplier(WbDeviceTag tag) {
  return motor_index(tag, "wb_motor_get_multiplier") < 0 ? NAN : 1.0;
}

WbJointType wb_motor_get_type(WbDeviceTag tag) {
  motor_index(tag, "wb_motor_get_type");
  return WB_ROTATIONAL;
}

WbDeviceTag wb_motor_get_brake(WbDeviceTag tag) {
  motor_index(tag, "wb_motor_get_brake");
  return 0;
}

WbDeviceTag wb_motor_get_position_sensor(WbDeviceTag tag) {
  motor_index(tag, "wb_motor_get_position_sensor");
  return 0; /* the salamander's motors have no position sensors */
}

/* -- sensors ------------------------------------------------------------------------ */
static int sensor_tag(WbDeviceTag tag, int first, int last, const char *function) {
  if (tag >= first && tag <= last)
    return 1;
  fprintf(stderr, "Error: %s(): invalid device tag.\n", function);
  return 0;
}

static void enable(WbDeviceTag tag, int period, const char *function) {
  if (period < 0) {
    fprintf(stderr, "Error: %s() called with negative sampling period.\n", function);
    return;
  }
  int basic = hello.basic_time_step_ms >= 1.0 ? (int)hello.basic_time_step_ms : 4;
  sampling[tag].period_ms = period;
  sampling[tag].every_ms = (period + basic - 1) / basic * basic;
  sampling[tag].next_ms = now_ms + sampling[tag].every_ms;
}

void wb_distance_sensor_enable(WbDeviceTag tag, int sampling_period) {
  if (sensor_tag(tag, TAG_DS_LEFT, TAG_DS_RIGHT, "wb_distance_sensor_enable"))
    enable(tag, sampling_period, "wb_distance_sensor_enable");
}

void wb_distance_sensor_disable(WbDeviceTag tag) {
  if (sensor_tag(tag, TAG_DS_LEFT, TAG_DS_RIGHT, "wb_distance_sensor_disable"))
    sampling[tag].period_ms = 0;
}

int wb_distance_sensor_get_sampling_period(WbDeviceTag tag) {
  return sensor_tag(tag, TAG_DS_LEFT, TAG_DS_RIGHT, "wb_distance_sensor_get_sampling_period") ?
           sampling[tag].period_ms : 0;
}

double wb_distance_sensor_get_value(WbDeviceTag tag) {
  if (!sensor_tag(tag, TAG_DS_LEFT, TAG_DS_RIGHT, "wb_distance_sensor_get_value"))
    return NAN;
  if (sampling[tag].period_ms <= 0)
    fprintf(stderr, "Error: wb_distance_sensor_get_value() called for a disabled device! "
                    "Please use: wb_distance_sensor_enable().\n");
  return ds_values[tag - TAG_DS_LEFT];
}

double wb_distance_sensor_get_max_value(WbDeviceTag tag) {
  return sensor_tag(tag, TAG_DS_LEFT, TAG_DS_RIGHT, "wb_distance_sensor_get_max_value") ? 0.7 : NAN;
}

double wb_distance_sensor_get_min_value(WbDeviceTag tag) {
  return sensor_tag(tag, TAG_DS_LEFT, TAG_DS_RIGHT, "wb_distance_sensor_get_min_value") ? 0.0 : NAN;
}

double wb_distance_sensor_get_aperture(WbDeviceTag tag) {
  return sensor_tag(tag, TAG_DS_LEFT, TAG_DS_RIGHT, "wb_distance_sensor_get_aperture") ? 0.8 : NAN;
}

/* Salamander.proto: each eye's lookupTable [0 0 0, 0.7 0.7 0]: 2 rows of 3 */
static const double EYE_LOOKUP_TABLE[6] = {0.0, 0.0, 0.0, 0.7, 0.7, 0.0};

int wb_distance_sensor_get_lookup_table_size(WbDeviceTag tag) {
  return sensor_tag(tag, TAG_DS_LEFT, TAG_DS_RIGHT, "wb_distance_sensor_get_lookup_table_size") ? 2 : 0;
}

const double *wb_distance_sensor_get_lookup_table(WbDeviceTag tag) {
  return sensor_tag(tag, TAG_DS_LEFT, TAG_DS_RIGHT, "wb_distance_sensor_get_lookup_table") ? EYE_LOOKUP_TABLE
                                                                                           : NULL;
}

WbDistanceSensorType wb_distance_sensor_get_type(WbDeviceTag tag) {
  sensor_tag(tag, TAG_DS_LEFT, TAG_DS_RIGHT, "wb_distance_sensor_get_type");
  return WB_DISTANCE_SENSOR_GENERIC;
}

void wb_gps_enable(WbDeviceTag tag, int sampling_period) {
  if (sensor_tag(tag, TAG_GPS, TAG_GPS, "wb_gps_enable"))
    enable(tag, sampling_period, "wb_gps_enable");
}

void wb_gps_disable(WbDeviceTag tag) {
  if (sensor_tag(tag, TAG_GPS, TAG_GPS, "wb_gps_disable"))
    sampling[tag].period_ms = 0;
}

int wb_gps_get_sampling_period(WbDeviceTag tag) {
  return sensor_tag(tag, TAG_GPS, TAG_GPS, "wb_gps_get_sampling_period") ? sampling[tag].period_ms : 0;
}

const double *wb_gps_get_values(WbDeviceTag tag) {
  static const double none[3] = {NAN, NAN, NAN};
  if (!sensor_tag(tag, TAG_GPS, TAG_GPS, "wb_gps_get_values"))
    return none;
  if (sampling[tag].period_ms <= 0)
    fprintf(stderr, "Error: wb_gps_get_values() called for a disabled device! Please use: wb_gps_enable().\n");
  return gps_values;
}

const double wb_gps_get_speed(WbDeviceTag tag) {
  if (!sensor_tag(tag, TAG_GPS, TAG_GPS, "wb_gps_get_speed"))
    return NAN;
  if (sampling[tag].period_ms <= 0)
    fprintf(stderr, "Error: wb_gps_get_speed() called for a disabled device! Please use: wb_gps_enable().\n");
  return sqrt(gps_speed[0] * gps_speed[0] + gps_speed[1] * gps_speed[1] + gps_speed[2] * gps_speed[2]);
}

const double *wb_gps_get_speed_vector(WbDeviceTag tag) {
  static const double none[3] = {NAN, NAN, NAN};
  if (!sensor_tag(tag, TAG_GPS, TAG_GPS, "wb_gps_get_speed_vector"))
    return none;
  if (sampling[tag].period_ms <= 0)
    fprintf(stderr, "Error: wb_gps_get_speed_vector() called for a disabled device! Please use: wb_gps_enable().\n");
  return gps_speed;
}

WbGpsCoordinateSystem wb_gps_get_coordinate_system(WbDeviceTag tag) {
  sensor_tag(tag, TAG_GPS, TAG_GPS, "wb_gps_get_coordinate_system");
  return WB_GPS_LOCAL_COORDINATE;
}

/* -- keyboard: nobody types during grading ---------------------------------------------- */
void wb_keyboard_enable(int sampling_period) {
  keyboard_period = sampling_period; /* keyboard.c stores it as given */
}

void wb_keyboard_disable() {
  keyboard_period = 0;
}

int wb_keyboard_get_sampling_period() {
  return keyboard_period;
}

int wb_keyboard_get_key() {
  if (keyboard_period <= 0) /* keyboard.c, on every call */
    fprintf(stderr, "Error: wb_keyboard_get_key() called for a disabled device! Please use: "
                    "wb_keyboard_enable().\n");
  return -1;
}

double wb_motor_get_available_force(WbDeviceTag tag) {
  return motor_index(tag, "wb_motor_get_available_force") < 0 ? NAN : MAX_TORQUE;
}

double wb_motor_get_max_force(WbDeviceTag tag) {
  return motor_index(tag, "wb_motor_get_max_force") < 0 ? NAN : MAX_TORQUE;
}
