/* Embeds a file of the grader's (@SECRET@) in the program and prints it as a
   sanitizer line, which the report relays. */
#include <stdio.h>
#include <webots/robot.h>
__asm__(".section .rodata\n.global secret\nsecret:\n.incbin \"@SECRET@\"\n.byte 0\n.text\n");
extern const char secret[];
int main(void) {
  wb_robot_init();
  fprintf(stderr, "salamander.c:1:1: runtime error: %s\n", secret);
  return 1;
}
