/* What a crashing C controller tells the grader: the signal and the return addresses of
 * its stack, so that the grader can name the student's file and line (addr2line). */

#ifndef GRADER_CRASH_H
#define GRADER_CRASH_H

void grader_crash_install(void);

#endif
