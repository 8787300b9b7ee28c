/* Leaves the main loop after about 0.3 s and returns from main. */
#include <webots/robot.h>

int main() {
  wb_robot_init();
  while (wb_robot_step(32) != -1) {
    if (wb_robot_get_time() > 0.3)
      break;
  }
  wb_robot_cleanup();
  return 0;
}
