/* Crashes with SIGSEGV (a store through a wild pointer) after about 0.3 s. */
#include <webots/robot.h>

static void write_through(double *where) {
  where[0] = 1.0; /* line 5: the crash */
}

int main() {
  wb_robot_init();
  while (wb_robot_step(32) != -1) {
    if (wb_robot_get_time() > 0.3)
      write_through((double *)16);
  }
  return 0;
}
