/* Swims, and when its eyes see something near (here: after 0.3 s of the fake world's
   falling readings), asks for a step longer than the rest of the run: the world must
   go on with its last commands to the end of the run. */
#include <webots/distance_sensor.h>
#include <webots/motor.h>
#include <webots/robot.h>

int main() {
  wb_robot_init();
  WbDeviceTag motor = wb_robot_get_device("motor_1");
  while (wb_robot_step(32) != -1) {
    wb_motor_set_position(motor, 0.4);
    if (wb_robot_get_time() >= 0.3) {
      wb_robot_step(-1); /* 2^32 - 1 ms, as Webots reads it */
      break;
    }
  }
  wb_robot_cleanup();
  return 0;
}
