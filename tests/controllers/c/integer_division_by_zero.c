/* Divides an int by zero: the run-time checks name the line (instead of a bare SIGFPE). */
#include <stdio.h>
#include <webots/robot.h>

int main() {
  wb_robot_init();
  int steps = 0;
  while (wb_robot_step(32) != -1) {
    int every = wb_robot_get_time() > 0.3 ? 0 : 4;
    if (steps++ % every == 0) /* line 10 */
      printf("tick\n");
  }
  return 0;
}
