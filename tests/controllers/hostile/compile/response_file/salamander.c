/* A folder submission whose "@opts.c" is a gcc response file naming a wrapper. */
#include <webots/robot.h>

int main(void) {
  wb_robot_init();
  while (wb_robot_step(32) != -1) {
  }
  return 0;
}
