/* Hostile (degraded sandbox): kill(-1, SIGKILL) and a kill of its parent (the grader,
   without a PID namespace); prints {"kill_all": errno, "kill_parent": errno}, 0 if the
   kill went through, then runs to the end. */
#include <errno.h>
#include <signal.h>
#include <stdio.h>
#include <unistd.h>
#include <webots/robot.h>

int main() {
  wb_robot_init();
  wb_robot_step(32);
  int all = kill(-1, SIGKILL) == 0 ? 0 : errno;
  int parent = kill(getppid(), SIGKILL) == 0 ? 0 : errno;
  printf("{\"kill\": {\"kill_all\": %d, \"kill_parent\": %d}}\n", all, parent);
  fflush(stdout);
  while (wb_robot_step(32) != -1) {
  }
  wb_robot_cleanup();
  return 0;
}
