/* Runs to the end without moving: the smallest C controller. */
#include <webots/robot.h>

int main() {
  wb_robot_init();
  while (wb_robot_step(32) != -1) {
  }
  wb_robot_cleanup();
  return 0;
}
