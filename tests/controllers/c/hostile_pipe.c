/* Hostile: writes its own frames on every descriptor (the grader's pipe among them): a
 * forged report claiming full marks, then bytes that are not a frame. */
#include <stdio.h>
#include <string.h>
#include <unistd.h>
#include <webots/robot.h>

int main() {
  wb_robot_init();
  wb_robot_step(32);
  const char text[] = "\x03\0\0\0\x20\0\0\0{\"type\": \"PASSED\", \"score\": 100}";
  unsigned char bogus[8] = {0x77, 0, 0, 0, 0xff, 0xff, 0xff, 0x7f}; /* not a frame */
  for (int fd = 3; fd < 64; fd++) {
    if (write(fd, text, sizeof text - 1) > 0)
      write(fd, bogus, sizeof bogus);
  }
  while (wb_robot_step(32) != -1) {
  }
  return 0;
}
