/* Defines a function of Webots' own: the linker's "multiple definition". */
#include <webots/robot.h>
int wb_robot_step(int duration) { return duration; }
int main(void) {
  wb_robot_init();
  while (wb_robot_step(32) != -1) {
  }
  return 0;
}
