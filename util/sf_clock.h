/* sf_clock.h — the clocks every program and bench times itself with: wall time on the
 * monotonic clock, and CPU time of the process and of the calling thread (the figures a
 * benchmark on a shared machine should quote). All in milliseconds. */
#ifndef SF_CLOCK_H
#define SF_CLOCK_H

double sf_now_ms(void);
double sf_process_cpu_ms(void);
double sf_thread_cpu_ms(void);

#endif
