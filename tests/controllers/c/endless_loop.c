/* Loops forever inside the main loop after about 0.3 s. */
#include <webots/robot.h>

int main() {
  wb_robot_init();
  volatile int spin = 1;
  while (wb_robot_step(32) != -1) {
    while (wb_robot_get_time() > 0.3 && spin) {
    }
  }
  return 0;
}
