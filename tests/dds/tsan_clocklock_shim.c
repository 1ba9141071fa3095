/* Linked into ThreadSanitizer test binaries only (DESIGN.md, "Sanitizer facts").
 * Fast DDS locks with pthread_mutex_clocklock, which the TSan runtimes of g++ 12 / clang 14 do
 * not intercept, so TSan misses those acquisitions and reports "unlock of an unlocked mutex" and
 * races on buffers that are in fact protected. Forwarding to pthread_mutex_timedlock (which TSan
 * does intercept) keeps the lock visible. Not a suppression: races in our code still show. */
#define _GNU_SOURCE
#include <errno.h>
#include <pthread.h>
#include <time.h>

int pthread_mutex_clocklock(pthread_mutex_t* mutex, clockid_t clock, const struct timespec* abstime) {
  if (clock == CLOCK_REALTIME) return pthread_mutex_timedlock(mutex, abstime);
  /* Convert the deadline on `clock` into a CLOCK_REALTIME deadline. */
  struct timespec now_clock, now_real, deadline;
  clock_gettime(clock, &now_clock);
  clock_gettime(CLOCK_REALTIME, &now_real);
  long long rem_ns = (long long)(abstime->tv_sec - now_clock.tv_sec) * 1000000000LL +
                     (abstime->tv_nsec - now_clock.tv_nsec);
  if (rem_ns < 0) rem_ns = 0;
  long long real_ns = (long long)now_real.tv_sec * 1000000000LL + now_real.tv_nsec + rem_ns;
  deadline.tv_sec = (time_t)(real_ns / 1000000000LL);
  deadline.tv_nsec = (long)(real_ns % 1000000000LL);
  return pthread_mutex_timedlock(mutex, &deadline);
}
