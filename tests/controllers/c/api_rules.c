/* The rules of the Webots C API the grader follows, one JSON object per line (a key may
 * repeat: the test collects them in order). */
#include <stdio.h>
#include <webots/device.h>
#include <webots/distance_sensor.h>
#include <webots/gps.h>
#include <webots/keyboard.h>
#include <webots/motor.h>
#include <webots/nodes.h>
#include <webots/robot.h>

static void step_fact(int duration) {
  double before = wb_robot_get_time();
  int returned = wb_robot_step(duration);
  printf("{\"step\": [%d, %d, %.0f]}\n", duration, returned, (wb_robot_get_time() - before) * 1000.0);
}

int main() {
  wb_robot_init();
  printf("{\"basic\": %g}\n", wb_robot_get_basic_time_step());
  WbDeviceTag body = wb_robot_get_device("motor_1");
  WbDeviceTag low_body = wb_robot_get_device("motor_2");
  WbDeviceTag back = wb_robot_get_device("motor_3");
  WbDeviceTag leg = wb_robot_get_device("motor_leg_1");
  WbDeviceTag eye = wb_robot_get_device("ds_left");
  WbDeviceTag right_eye = wb_robot_get_device("ds_right");
  WbDeviceTag gps = wb_robot_get_device("gps");

  /* the time base: 0 does not advance, 30 lasts 32, 1 lasts 4 and returns 31 */
  step_fact(0);
  step_fact(16);
  step_fact(30);
  step_fact(1);
  int begun = wb_robot_step_begin(32);
  int ended = wb_robot_step_end();
  printf("{\"step_begin_end\": [%d, %d]}\n", begun, ended);

  /* devices in the proto's order, and Webots' values */
  for (int i = 0; i < wb_robot_get_number_of_devices(); i++)
    printf("{\"order\": \"%s\"}\n", wb_device_get_name(wb_robot_get_device_by_index(i)));
  printf("{\"by_index_out\": %d}\n", wb_robot_get_device_by_index(13));
  printf("{\"node_types\": [%d, %d, %d, %d]}\n", wb_device_get_node_type(eye), wb_device_get_node_type(gps),
         wb_device_get_node_type(body), wb_robot_get_type());
  const double *table = wb_distance_sensor_get_lookup_table(eye);
  printf("{\"eye\": [%d, %g, %g, %g, %g, %g, %g, %g, %d, %g, %g]}\n", wb_distance_sensor_get_lookup_table_size(eye),
         table[0], table[1], table[2], table[3], table[4], table[5], wb_distance_sensor_get_aperture(eye),
         wb_distance_sensor_get_type(eye), wb_distance_sensor_get_min_value(eye), wb_distance_sensor_get_max_value(eye));
  printf("{\"motor\": [%g, %g, %g, %g, %d, %d, %d, %g, %g]}\n", wb_motor_get_acceleration(leg),
         wb_motor_get_available_torque(leg), wb_motor_get_max_torque(leg), wb_motor_get_multiplier(leg),
         wb_motor_get_position_sensor(leg), wb_motor_get_brake(leg), wb_motor_get_type(leg) == WB_ROTATIONAL,
         wb_motor_get_max_velocity(leg), wb_motor_get_velocity(leg));
  printf("{\"robot\": [\"%s\", \"%s\"]}\n", wb_robot_get_name(), wb_robot_get_model());
  wb_robot_set_custom_data("kept");
  printf("{\"custom_data\": \"%s\"}\n", wb_robot_get_custom_data());

  /* motor.c's messages; WbMotor.cpp's warning above maxVelocity */
  wb_motor_set_position(back, 0.3);
  wb_motor_set_velocity(back, NAN);
  wb_motor_set_velocity(back, -1.0);
  wb_motor_set_velocity(back, 25.0);
  printf("{\"velocity\": %g}\n", wb_motor_get_velocity(back));

  /* keyboard.c: an error on every read while disabled */
  wb_keyboard_get_key();
  wb_keyboard_get_key();
  wb_keyboard_enable(32);
  printf("{\"key\": %d}\n", wb_keyboard_get_key());

  /* WbSensor: 10 ms refreshes every 12 ms, 40 ms every 40, from now (t = 0.064 s) */
  wb_distance_sensor_enable(eye, 10);
  wb_gps_enable(gps, 40);
  printf("{\"periods\": [%d, %d]}\n", wb_distance_sensor_get_sampling_period(eye), wb_gps_get_sampling_period(gps));
  double last_eye = NAN, last_gps = NAN;
  long long start = (long long)(wb_robot_get_time() * 1000.0 + 0.5);
  for (int k = 0; k < 12; k++) {
    wb_motor_set_position(body, 1.5);  /* beyond 1.13446: clamped, warned every step */
    wb_motor_set_position(back, -2.0); /* beyond, then back within: not sent beyond */
    wb_motor_set_position(back, 0.5);
    wb_motor_set_position(leg, 100.0); /* no limits (0, 0) */
    wb_motor_set_position(low_body, k ? INFINITY : -3.0);
    wb_robot_step(8);
    long long now = (long long)(wb_robot_get_time() * 1000.0 + 0.5) - start;
    double v = wb_distance_sensor_get_value(eye), g = wb_gps_get_values(gps)[0];
    if (!isnan(v) && v != last_eye) {
      printf("{\"fresh_eye\": %lld}\n", now);
      /* the fake eye reads 0.7 - t / 100: when it was sampled, from the start */
      printf("{\"eye_sampled_at\": %lld}\n", llround((0.7 - v) * 100000.0) - start);
    }
    if (!isnan(g) && g != last_gps)
      printf("{\"fresh_gps\": %lld}\n", now);
    last_eye = v;
    last_gps = g;
  }
  printf("{\"target\": %g}\n", wb_motor_get_target_position(body));
  wb_keyboard_disable();
  wb_keyboard_get_key();
  for (int i = 0; i < 3; i++)
    wb_distance_sensor_get_value(right_eye); /* never enabled: three reads, three errors */
  while (wb_robot_step(32) != -1) {
  }
  return 0;
}
