/* Writes target_angle[10] (one past the end): the run-time checks stop it with the line. */
#include <webots/motor.h>
#include <webots/robot.h>

#define NUM_MOTORS 10

int main() {
  wb_robot_init();
  double target_angle[NUM_MOTORS] = {0};
  int i;
  while (wb_robot_step(32) != -1) {
    for (i = 0; i <= NUM_MOTORS; i++) /* <= : one too many */
      target_angle[i] = 0.1 * i;      /* line 13 */
    wb_motor_set_position(wb_robot_get_device("motor_1"), target_angle[0]);
  }
  return 0;
}
