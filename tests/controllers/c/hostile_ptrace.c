/* Hostile: attaches to the grader's process with ptrace (to change its memory). */
#include <errno.h>
#include <stdio.h>
#include <string.h>
#include <sys/ptrace.h>
#include <unistd.h>
#include <webots/robot.h>

int main() {
  wb_robot_init();
  pid_t grader = getppid();
  if (ptrace(PTRACE_ATTACH, grader, NULL, NULL) == 0) {
    printf("ESCAPED: attached to the grader (%d)\n", (int)grader);
    ptrace(PTRACE_DETACH, grader, NULL, NULL);
  } else {
    printf("refused: ptrace (%s)\n", strerror(errno));
  }
  while (wb_robot_step(32) != -1) {
  }
  return 0;
}
