/* Frames of the grader's pipe protocol, version "SGv3": the layout, field by field, is
 * documented in grader/sandbox/webots/_grader_protocol.py, which the grader's side and
 * the Python child use. This is the one C file that knows it.
 *
 *   HELLO     <4sdq10d10d10d  magic, basic time step (ms), seed, 10 min, 10 max positions,
 *                             10 max velocities                                (260 bytes)
 *   TO_CHILD  <B7x9d          tag (1 readings, 2 over), time, ds_left, ds_right,
 *                             gps x y z, gps vx vy vz                           (80 bytes)
 *   STEP      <B3xI10d10d3H   tag 1, duration (ms), 10 targets, 10 velocities,
 *                             3 sample offsets (basic steps before the end)   (174 bytes)
 *   TEXT      <B3xI + text    tag (2 note, 3 error, 4 exit), byte count, UTF-8 text
 *
 * Little-endian, fixed offsets, one write per frame (all below PIPE_BUF: atomic). */

#include "grader_wire.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#define N GRADER_N_MOTORS
#define HELLO_SIZE (4 + 8 + 8 + 8 * 3 * N)
#define TO_CHILD_SIZE (8 + 9 * 8)
#define STEP_SIZE (8 + 8 * 2 * N + 3 * 2)
#define TEXT_MAX 16384

static int fd_in = -1, fd_out = -1;
static int over = 0;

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
  if (read_exact(buf, sizeof buf) != 0 || memcmp(buf, "SGv3", 4) != 0)
    return -1;
  hello->basic_time_step_ms = get_double(buf + 4);
  memcpy(&hello->seed, buf + 12, 8);
  for (int i = 0; i < N; i++) {
    hello->min_position[i] = get_double(buf + 20 + 8 * i);
    hello->max_position[i] = get_double(buf + 20 + 8 * (N + i));
    hello->max_velocity[i] = get_double(buf + 20 + 8 * (2 * N + i));
  }
  return 0;
}

int grader_wire_send_step(const double targets[N], const double velocities[N],
                          unsigned int duration_ms, const unsigned short offsets[3]) {
  if (over)
    return 1;
  unsigned char buf[STEP_SIZE];
  memset(buf, 0, 8);
  buf[0] = 1;
  memcpy(buf + 4, &duration_ms, 4);
  memcpy(buf + 8, targets, 8 * N);
  memcpy(buf + 8 + 8 * N, velocities, 8 * N);
  memcpy(buf + 8 + 16 * N, offsets, 3 * 2);
  if (write_all(buf, sizeof buf) != 0) {
    over = 1;
    return 1;
  }
  return 0;
}

int grader_wire_read_readings(GraderReadings *out) {
  if (over)
    return 1;
  unsigned char in[TO_CHILD_SIZE];
  if (read_exact(in, sizeof in) != 0 || in[0] != 1) {
    over = 1;
    return 1;
  }
  out->time_s = get_double(in + 8);
  out->ds_left = get_double(in + 16);
  out->ds_right = get_double(in + 24);
  for (int k = 0; k < 3; k++) {
    out->gps[k] = get_double(in + 32 + 8 * k);
    out->gps_velocity[k] = get_double(in + 56 + 8 * k);
  }
  return 0;
}

int grader_wire_over(void) {
  return over;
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
