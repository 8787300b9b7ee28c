/* Crashes with SIGFPE: floating-point traps enabled, then a division by zero. */
#define _GNU_SOURCE
#include <fenv.h>
#include <stdio.h>
#include <webots/robot.h>

int main() {
  wb_robot_init();
  feenableexcept(FE_DIVBYZERO);
  volatile double zero = 0.0;
  while (wb_robot_step(32) != -1) {
    if (wb_robot_get_time() > 0.3)
      printf("%f\n", 1.0 / zero); /* line 13 */
  }
  return 0;
}
