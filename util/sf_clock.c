/* sf_clock.c — monotonic wall time and CPU time (see sf_clock.h). */
#include "sf_clock.h"

#include <time.h>

static double ms_of(clockid_t id)
{
    struct timespec ts;
    clock_gettime(id, &ts);
    return (double)ts.tv_sec * 1e3 + (double)ts.tv_nsec / 1e6;
}

double sf_now_ms(void) { return ms_of(CLOCK_MONOTONIC); }
double sf_process_cpu_ms(void) { return ms_of(CLOCK_PROCESS_CPUTIME_ID); }
double sf_thread_cpu_ms(void) { return ms_of(CLOCK_THREAD_CPUTIME_ID); }
