/* Frames of the grader's pipe protocol, protocol "SGv1" (see _grader_protocol.py):
 *
 *   HELLO     <4sdq10d10d   magic, basic time step (ms), seed, 10 min, 10 max positions
 *   TO_CHILD  <B7x6d        tag (1 readings, 2 over), time, ds_left, ds_right, gps x y z
 *   STEP      <B3xI10d      tag 1, number of 32 ms control steps, 10 targets
 *   TEXT      <B3xI + text  tag (2 note, 3 error, 4 exit), byte count, UTF-8 text
 *
 * Little-endian, fixed offsets, one write per frame (all below PIPE_BUF: atomic). */

#include "grader_wire.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#define HELLO_SIZE (4 + 8 + 8 + 8 * 2 * GRADER_N_MOTORS)
#define TO_CHILD_SIZE (8 + 6 * 8)
#define STEP_SIZE (8 + 8 * GRADER_N_MOTORS)
#define TEXT_MAX 16384
#define CONTROL_STEP_MS 32

static int fd_in = -1, fd_out = -1;
static int over = 0;
static int warned_rounding = 0;

static int read_exact(unsigned char *buf, size_t n) {
  size_t got = 0;
  while (got < n) {
    ssize_t r = read(fd_in, buf + got, n - got);
    if (r < 0 && errno == EINTR)
      continue;
    if (r <= 0)
      return -1;
    got += (size_t)r;
  }
  return 0;
}

static int write_all(const unsigned char *buf, size_t n) {
  size_t done = 0;
  while (done < n) {
    ssize_t w = write(fd_out, buf + done, n - done);
    if (w < 0 && errno == EINTR)
      continue;
    if (w <= 0)
      return -1;
    done += (size_t)w;
  }
  return 0;
}

static double get_double(const unsigned char *p) {
  double d;
  memcpy(&d, p, 8); /* x86-64 and aarch64 are little-endian, as the frames */
  return d;
}

int grader_wire_open(GraderHello *hello) {
  const char *fds = getenv("SALAMANDER_GRADER_FDS");
  if (fds == NULL || sscanf(fds, "%d,%d", &fd_in, &fd_out) != 2)
    return -1;
  unsetenv("SALAMANDER_GRADER_FDS");
  unsigned char buf[HELLO_SIZE];
  if (read_exact(buf, sizeof buf) != 0 || memcmp(buf, "SGv1", 4) != 0)
    return -1;
  hello->basic_time_step_ms = get_double(buf + 4);
  memcpy(&hello->seed, buf + 12, 8);
  for (int i = 0; i < GRADER_N_MOTORS; i++) {
    hello->min_position[i] = get_double(buf + 20 + 8 * i);
    hello->max_position[i] = get_double(buf + 20 + 8 * (GRADER_N_MOTORS + i));
  }
  return 0;
}

int grader_wire_step(const double targets[GRADER_N_MOTORS],
                     const double velocities[GRADER_N_MOTORS], int duration_ms,
                     GraderReadings *out) {
  (void)velocities; /* this protocol has no velocities: the motors run at their maximum */
  if (over)
    return 1;
  /* this protocol steps in whole 32 ms control steps, as the Python controller module */
  int n_steps = duration_ms <= 0 ? 1 : (duration_ms + CONTROL_STEP_MS - 1) / CONTROL_STEP_MS;
  if (n_steps * CONTROL_STEP_MS != duration_ms && !warned_rounding) {
    warned_rounding = 1;
    fprintf(stderr, "Warning: wb_robot_step(%d): the grader steps in multiples of %d ms; using %d ms.\n",
            duration_ms, CONTROL_STEP_MS, n_steps * CONTROL_STEP_MS);
  }
  unsigned char buf[STEP_SIZE];
  memset(buf, 0, 8);
  buf[0] = 1;
  unsigned int count = (unsigned int)n_steps;
  memcpy(buf + 4, &count, 4);
  memcpy(buf + 8, targets, 8 * GRADER_N_MOTORS);
  if (write_all(buf, sizeof buf) != 0) {
    over = 1;
    return 1;
  }
  unsigned char in[TO_CHILD_SIZE];
  if (read_exact(in, sizeof in) != 0 || in[0] != 1) {
    over = 1;
    return 1;
  }
  out->time_s = get_double(in + 8);
  out->ds_left = get_double(in + 16);
  out->ds_right = get_double(in + 24);
  for (int k = 0; k < 3; k++)
    out->gps[k] = get_double(in + 32 + 8 * k);
  return 0;
}

void grader_wire_text(int tag, const char *text, size_t length) {
  if (fd_out < 0)
    return;
  if (length > TEXT_MAX)
    length = TEXT_MAX;
  unsigned char frame[8 + TEXT_MAX];
  memset(frame, 0, 8);
  frame[0] = (unsigned char)tag;
  unsigned int count = (unsigned int)length;
  memcpy(frame + 4, &count, 4);
  memcpy(frame + 8, text, length);
  write_all(frame, 8 + length); /* one write: a frame is never split by another */
}
