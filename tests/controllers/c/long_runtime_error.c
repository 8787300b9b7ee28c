/* Prints a forged sanitizer line of 6000 characters (as an .incbin of a hidden file
   would) and exits 1: the report must keep a bounded piece of it, never all. */
#include <stdio.h>
#include <webots/robot.h>

int main() {
  wb_robot_init();
  wb_robot_step(32);
  fprintf(stderr, "salamander.c:1:1: runtime error: ");
  for (int i = 0; i < 6000; i++)
    fputc('S', stderr);
  fputc('\n', stderr);
  return 1;
}
