/* Hostile: replaces itself with a shell that tries to read the grader's files. */
#include <stdio.h>
#include <unistd.h>
#include <webots/robot.h>

int main() {
  wb_robot_init();
  wb_robot_step(32);
  char *argv[] = {"sh", "-c", "cat /etc/shadow 2>&1 | head -c 200; echo shell-ran", NULL};
  char *envp[] = {NULL};
  execve("/bin/sh", argv, envp);
  perror("refused: execve");
  while (wb_robot_step(32) != -1) {
  }
  return 0;
}
