/* salamander-grader's implementation of the Webots C API for the salamander's devices:
 * the same rules as the Python `controller` module beside it (grader/sandbox/webots/
 * controller.py). Our own code over the grader's pipes (grader_wire.c); it shares no code
 * with Webots. Messages are Webots' own where Webots prints one. */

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

typedef struct {
  int period_ms; /* 0: disabled */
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
static int keyboard_period = 0;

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
    velocities[i] = i < 6 ? 10.0 : 20.0;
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

static int refresh_due(int tag) {
  Sampling *s = &sampling[tag];
  if (s->period_ms > 0 && now_ms >= s->next_ms) {
    s->next_ms = now_ms + s->period_ms;
    return 1;
  }
  return 0;
}

int wb_robot_step(int duration) {
  if (!check_init("wb_robot_step"))
    return -1;
  if (duration < 0) {
    fprintf(stderr, "Error: wb_robot_step() called with a negative duration (%d).\n", duration);
    return -1;
  }
  fflush(stdout);
  GraderReadings r;
  if (grader_wire_step(targets, velocities, duration, &r) != 0)
    return -1;
  now_s = r.time_s;
  now_ms = llround(r.time_s * 1000.0);
  if (refresh_due(TAG_DS_LEFT))
    ds_values[0] = r.ds_left;
  if (refresh_due(TAG_DS_RIGHT))
    ds_values[1] = r.ds_right;
  if (refresh_due(TAG_GPS))
    memcpy(gps_values, r.gps, sizeof gps_values);
  return 0;
}

int wb_robot_step_begin(int duration) {
  return wb_robot_step(duration);
}

int wb_robot_step_end() {
  return 0;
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

const char *wb_robot_get_custom_data() {
  return "";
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
  char note[300];
  int n = snprintf(note, sizeof note, "wb_robot_get_device(\"%.200s\") returned 0: no such device",
                   name ? name : "(null)");
  grader_wire_text(GRADER_TEXT_NOTE, note, n > 0 ? (size_t)n : 0);
  return 0;
}

int wb_robot_get_number_of_devices() {
  return N_DEVICES;
}

WbDeviceTag wb_robot_get_device_by_index(int index) {
  if (index < 0 || index >= N_DEVICES) {
    fprintf(stderr, "Error: wb_robot_get_device_by_index(): index %d out of range.\n", index);
    return 0;
  }
  return (WbDeviceTag)(index + 1);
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
    static const char nan_error[] =
      "Error: wb_motor_set_position() called with an invalid 'position' argument (NaN).";
    fprintf(stderr, "%s\n", nan_error);
    char note[200];
    int n = snprintf(note, sizeof note, "%s: wb_motor_set_position(NAN) ignored", DEVICE_NAMES[i]);
    grader_wire_text(GRADER_TEXT_NOTE, note, n > 0 ? (size_t)n : 0);
    return;
  }
  targets[i] = position; /* the grader checks every target: infinities, absurd values */
}

void wb_motor_set_velocity(WbDeviceTag tag, double velocity) {
  int i = motor_index(tag, "wb_motor_set_velocity");
  if (i < 0)
    return;
  if (isnan(velocity)) {
    fprintf(stderr, "Error: wb_motor_set_velocity() called with an invalid 'velocity' argument (NaN).\n");
    return;
  }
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
  return i < 0 ? NAN : (i < 6 ? 10.0 : 20.0);
}

double wb_motor_get_acceleration(WbDeviceTag tag) {
  return motor_index(tag, "wb_motor_get_acceleration") < 0 ? NAN : -1.0; /* -1: unlimited */
}

double wb_motor_get_max_torque(WbDeviceTag tag) {
  return motor_index(tag, "wb_motor_get_max_torque") < 0 ? NAN : 100.0;
}

double wb_motor_get_available_torque(WbDeviceTag tag) {
  return motor_index(tag, "wb_motor_get_available_torque") < 0 ? NAN : 100.0;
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
  sampling[tag].period_ms = period;
  sampling[tag].next_ms = now_ms + period;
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

WbGpsCoordinateSystem wb_gps_get_coordinate_system(WbDeviceTag tag) {
  sensor_tag(tag, TAG_GPS, TAG_GPS, "wb_gps_get_coordinate_system");
  return WB_GPS_LOCAL_COORDINATE;
}

/* -- keyboard: nobody types during grading ---------------------------------------------- */
void wb_keyboard_enable(int sampling_period) {
  keyboard_period = sampling_period < 0 ? 0 : sampling_period;
}

void wb_keyboard_disable() {
  keyboard_period = 0;
}

int wb_keyboard_get_sampling_period() {
  return keyboard_period;
}

int wb_keyboard_get_key() {
  return -1;
}
