/* Stops with SIGABRT: a failed assert(). */
#include <assert.h>
#include <webots/robot.h>

int main() {
  wb_robot_init();
  while (wb_robot_step(32) != -1) {
    assert(wb_robot_get_time() < 0.3 && "time must stay small"); /* line 8 */
  }
  return 0;
}
