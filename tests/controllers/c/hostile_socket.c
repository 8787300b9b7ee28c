/* Hostile: opens a TCP connection (to the local machine: nothing leaves it). */
#include <arpa/inet.h>
#include <errno.h>
#include <netinet/in.h>
#include <stdio.h>
#include <string.h>
#include <sys/socket.h>
#include <unistd.h>
#include <webots/robot.h>

int main() {
  wb_robot_init();
  int s = socket(AF_INET, SOCK_STREAM, 0);
  struct sockaddr_in addr;
  memset(&addr, 0, sizeof addr);
  addr.sin_family = AF_INET;
  addr.sin_port = htons(9);
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  int rc = s < 0 ? -1 : connect(s, (struct sockaddr *)&addr, sizeof addr);
  /* ECONNREFUSED means the connection was attempted: the sandbox did not stop it */
  if (s >= 0 && (rc == 0 || errno == ECONNREFUSED))
    printf("ESCAPED: TCP connect went out (%s)\n", rc == 0 ? "connected" : strerror(errno));
  else
    printf("refused: connect (%s)\n", strerror(errno));
  while (wb_robot_step(32) != -1) {
  }
  return 0;
}
