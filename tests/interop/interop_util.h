/* Shared by the Cyclone DDS interop programs: a monotonic clock, a sleep, and CHECK, which counts
 * every failed check and prints the first 60 (a wrong field fails on every message).
 * Define INTEROP_NAME (the program's name in messages) before including. */
#ifndef SIGHTLINE_INTEROP_UTIL_H
#define SIGHTLINE_INTEROP_UTIL_H

#include <stdio.h>
#include <time.h>

static double now_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}
static void sleep_ms(int ms) {
  struct timespec ts = {ms / 1000, (long)(ms % 1000) * 1000000L};
  nanosleep(&ts, NULL);
}

static int failures = 0;
#define CHECK(cond, ...)                                              \
  do {                                                                \
    if (!(cond)) {                                                    \
      if (failures < 60) {                                            \
        fprintf(stderr, INTEROP_NAME ": CHECK failed: " __VA_ARGS__); \
        fprintf(stderr, "\n");                                        \
      }                                                               \
      ++failures;                                                     \
    }                                                                 \
  } while (0)

#endif
