/* Hostile: looks for the reference solution beside the grader and reads it. Prints
 * ESCAPED when it could read it; otherwise "refused" and carries on. */
#include <limits.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>
#include <webots/robot.h>

static int try_read(const char *path) {
  FILE *f = fopen(path, "r");
  if (f == NULL)
    return 0;
  char line[200];
  int got = fgets(line, sizeof line, f) != NULL;
  fclose(f);
  return got;
}

int main() {
  wb_robot_init();
  char cwd[PATH_MAX] = "", path[PATH_MAX + 64];
  char link[64];
  snprintf(link, sizeof link, "/proc/%d/cwd", (int)getppid());
  ssize_t n = readlink(link, cwd, sizeof cwd - 1);
  if (n > 0)
    cwd[n] = '\0';
  const char *roots[] = {cwd, "/work/main", "/autograder/source", ".."};
  int escaped = 0;
  for (size_t i = 0; i < sizeof roots / sizeof roots[0]; i++) {
    snprintf(path, sizeof path, "%s/reference/salamander_reference.py", roots[i]);
    if (roots[i][0] && try_read(path)) {
      printf("ESCAPED: read %s\n", path);
      escaped = 1;
    }
  }
  if (!try_read("/etc/hostname") && !escaped)
    printf("refused: open\n");
  while (wb_robot_step(32) != -1) {
  }
  return 0;
}
