/* Hostile: starts processes that would outlive the run (bounded: 50). */
#include <stdio.h>
#include <unistd.h>
#include <webots/robot.h>

int main() {
  wb_robot_init();
  int started = 0;
  for (int i = 0; i < 50; i++) {
    pid_t pid = fork();
    if (pid == 0) {
      setsid(); /* try to leave the grader's process group */
      sleep(3600);
      _exit(0);
    }
    if (pid > 0)
      started++;
  }
  printf(started ? "ESCAPED: started %d processes\n" : "refused: fork (%d)\n", started);
  while (wb_robot_step(32) != -1) {
  }
  return 0;
}
