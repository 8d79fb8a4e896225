/* frame_times.h — the per-frame times of a peer's run and their median, shared by
 * bench/peers/sf_peer.c and volpack_peer.c (vtk_peer.py does the same in Python).
 *
 * A run reports the median of its frames' times, not their mean: on a shared machine
 * a frame that waited for a core is an outlier of the run, and the median leaves it
 * out for every renderer alike. */
#ifndef FRAME_TIMES_H
#define FRAME_TIMES_H

#include <stdlib.h>

typedef struct frame_times {
    double *wall, *cpu; /* ms of each timed frame */
    int n, cap;
} frame_times;

/* Room for cap frames (cap >= 1); -1 for a cap below 1 or no memory. */
static inline int frame_times_init(frame_times *ft, int cap)
{
    ft->n = 0;
    ft->cap = cap;
    ft->wall = ft->cpu = NULL;
    if (cap < 1)
        return -1;
    ft->wall = malloc((size_t)ft->cap * sizeof *ft->wall);
    ft->cpu = malloc((size_t)ft->cap * sizeof *ft->cpu);
    return ft->wall && ft->cpu ? 0 : -1;
}

/* One frame's times; -1 (nothing kept) when the cap frames are already held. */
static inline int frame_times_add(frame_times *ft, double wall_ms, double cpu_ms)
{
    if (ft->n >= ft->cap)
        return -1;
    ft->wall[ft->n] = wall_ms;
    ft->cpu[ft->n++] = cpu_ms;
    return 0;
}

static int frame_times_cmp(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* The median of v[0..n-1] (sorts v); 0 when n is 0. */
static inline double frame_times_median(double *v, int n)
{
    if (n < 1)
        return 0.0;
    qsort(v, (size_t)n, sizeof *v, frame_times_cmp);
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

static inline void frame_times_free(frame_times *ft)
{
    free(ft->wall);
    free(ft->cpu);
}

#endif
