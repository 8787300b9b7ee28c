/* Prints what the C API answers, one JSON object per line, for the tests. */
#include <stdio.h>
#include <webots/device.h>
#include <webots/distance_sensor.h>
#include <webots/gps.h>
#include <webots/keyboard.h>
#include <webots/motor.h>
#include <webots/robot.h>

int main() {
  wb_robot_init();
  WbDeviceTag m1 = wb_robot_get_device("motor_1");
  WbDeviceTag leg = wb_robot_get_device("motor_leg_1");
  WbDeviceTag left = wb_robot_get_device("ds_left");
  WbDeviceTag gps = wb_robot_get_device("gps");
  WbDeviceTag missing = wb_robot_get_device("motor_7");
  printf("{\"missing_tag\": %d}\n", missing);
  printf("{\"basic_time_step\": %.17g}\n", wb_robot_get_basic_time_step());
  printf("{\"name\": \"%s\"}\n", wb_robot_get_name());
  printf("{\"devices\": %d}\n", wb_robot_get_number_of_devices());
  printf("{\"node_types\": [%d, %d, %d]}\n", wb_device_get_node_type(m1) == WB_NODE_ROTATIONAL_MOTOR,
         wb_device_get_node_type(left) == WB_NODE_DISTANCE_SENSOR, wb_device_get_node_type(gps) == WB_NODE_GPS);
  printf("{\"body_limits\": [%.17g, %.17g]}\n", wb_motor_get_min_position(m1), wb_motor_get_max_position(m1));
  printf("{\"leg_limits\": [%.17g, %.17g]}\n", wb_motor_get_min_position(leg), wb_motor_get_max_position(leg));
  printf("{\"left_before_enable_is_nan\": %d}\n", isnan(wb_distance_sensor_get_value(left)));
  wb_distance_sensor_enable(left, 32);
  wb_gps_enable(gps, 64);
  wb_keyboard_enable(32);
  printf("{\"key\": %d}\n", wb_keyboard_get_key());
  wb_motor_set_position(m1, 0.25);
  wb_motor_set_position(missing, 1.0); /* Webots: an error message, nothing happens */
  printf("{\"target\": %.17g}\n", wb_motor_get_target_position(m1));
  printf("{\"time_before\": %.17g}\n", wb_robot_get_time());
  while (wb_robot_step(32) != -1) {
    printf("{\"time\": %.17g}\n", wb_robot_get_time());
    printf("{\"left\": %.17g}\n", wb_distance_sensor_get_value(left));
    printf("{\"gps_refreshed\": %d}\n", !isnan(wb_gps_get_values(gps)[0]));
  }
  return 0;
}
