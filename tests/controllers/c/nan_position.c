/* Sends NaN to motor_2 after about 0.3 s: Webots ignores it with an error message. */
#include <math.h>
#include <webots/motor.h>
#include <webots/robot.h>

int main() {
  wb_robot_init();
  WbDeviceTag motor = wb_robot_get_device("motor_2");
  while (wb_robot_step(32) != -1)
    wb_motor_set_position(motor, wb_robot_get_time() > 0.3 ? NAN : 0.5);
  return 0;
}
