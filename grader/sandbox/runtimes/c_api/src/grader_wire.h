/* The C controller's end of the pipes to the grader: the one file that knows the frame
 * layout is grader_wire.c (mirroring grader/sandbox/webots/_grader_protocol.py). The
 * Webots API in webots_api.c only calls these functions. */

#ifndef GRADER_WIRE_H
#define GRADER_WIRE_H

#include <stddef.h>

#define GRADER_N_MOTORS 10

typedef struct {
  double basic_time_step_ms;
  long long seed;
  double min_position[GRADER_N_MOTORS];
  double max_position[GRADER_N_MOTORS];
  double max_velocity[GRADER_N_MOTORS];
} GraderHello;

typedef struct {
  double time_s;
  double ds_left;
  double ds_right;
  double gps[3];
  double gps_velocity[3];
} GraderReadings;

enum { GRADER_TEXT_NOTE = 2, GRADER_TEXT_ERROR = 3, GRADER_TEXT_EXIT = 4 };

/* Take the pipes named by SALAMANDER_GRADER_FDS ("IN,OUT") and read the HELLO frame.
 * 0 on success; -1 when the program was not started by the grader. */
int grader_wire_open(GraderHello *hello);

/* Send the targets and velocities for the next `duration_ms` (1 .. 2^32-1; a step of 0
 * never crosses the pipe), and the basic steps before its end at which ds_left, ds_right
 * and the GPS are sampled (0: at the end). 0: sent; 1: the run is over (or the grader
 * has gone). */
int grader_wire_send_step(const double targets[GRADER_N_MOTORS],
                          const double velocities[GRADER_N_MOTORS], unsigned int duration_ms,
                          const unsigned short offsets[3]);

/* Wait for the readings at the end of the step sent. 0: readings in `out`; 1: over. */
int grader_wire_read_readings(GraderReadings *out);

/* Whether the grader has said the run is over (or gone). */
int grader_wire_over(void);

/* A text frame (NOTE, ERROR or EXIT); async-signal-safe (plain write calls). */
void grader_wire_text(int tag, const char *text, size_t length);

#endif
