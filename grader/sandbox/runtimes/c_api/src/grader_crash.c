/* A handler for the fatal signals (SIGSEGV, SIGFPE, SIGBUS, SIGILL, SIGABRT): it sends
 * the grader an ERROR frame {"kind": "signal", "signal": N, "frames": ["0x...", ...]}
 * and dies of the same signal, so that the grader sees the signal as the exit status.
 * The program is linked without PIE, so its return addresses are addresses in the file
 * that addr2line resolves to the student's file and line in the grader's process. Runs
 * on its own stack (a stack overflow is a SIGSEGV too) and calls only async-signal-safe
 * functions (backtrace() is made safe by calling it once beforehand: it loads libgcc). */

#include "grader_crash.h"

#include <execinfo.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>

#include "grader_wire.h"

#define MAX_FRAMES 48
#define ALT_STACK_SIZE (128 * 1024)

static char alt_stack[ALT_STACK_SIZE];
static char report[64 + MAX_FRAMES * 24];

static size_t put(size_t at, const char *text) {
  size_t n = strlen(text);
  if (at + n < sizeof report) {
    memcpy(report + at, text, n);
    at += n;
  }
  return at;
}

static size_t put_hex(size_t at, unsigned long value) {
  char digits[2 + 16 + 1];
  int k = (int)sizeof digits - 1;
  digits[k] = '\0';
  do {
    digits[--k] = "0123456789abcdef"[value & 0xf];
    value >>= 4;
  } while (value && k > 2);
  digits[--k] = 'x';
  digits[--k] = '0';
  return put(at, digits + k);
}

static void on_fatal_signal(int sig, siginfo_t *info, void *context) {
  (void)info;
  (void)context;
  void *frames[MAX_FRAMES];
  int n = backtrace(frames, MAX_FRAMES);
  size_t at = put(0, "{\"kind\": \"signal\", \"signal\": ");
  char number[4] = {(char)('0' + sig / 10), (char)('0' + sig % 10), '\0', '\0'};
  at = put(at, sig >= 10 ? number : number + 1);
  at = put(at, ", \"frames\": [");
  for (int i = 0; i < n; i++) {
    at = put(at, i ? ", \"" : "\"");
    at = put_hex(at, (unsigned long)frames[i]);
    at = put(at, "\"");
  }
  at = put(at, "]}");
  grader_wire_text(GRADER_TEXT_ERROR, report, at);
  signal(sig, SIG_DFL);
  raise(sig);
}

void grader_crash_install(void) {
  void *warm[2];
  backtrace(warm, 2);
  stack_t ss;
  ss.ss_sp = alt_stack;
  ss.ss_size = sizeof alt_stack;
  ss.ss_flags = 0;
  sigaltstack(&ss, NULL);
  struct sigaction sa;
  memset(&sa, 0, sizeof sa);
  sa.sa_sigaction = on_fatal_signal;
  sa.sa_flags = SA_SIGINFO | SA_ONSTACK | SA_RESETHAND;
  sigemptyset(&sa.sa_mask);
  const int fatal[] = {SIGSEGV, SIGFPE, SIGBUS, SIGILL, SIGABRT};
  for (size_t i = 0; i < sizeof fatal / sizeof fatal[0]; i++)
    sigaction(fatal[i], &sa, NULL);
}
