/* peer_cameras.h — a case's cameras and the frames a run may time, shared by
 * bench/peers/sf_peer.c and volpack_peer.c: NAME.cam holds one camera a line, ten
 * numbers ("eye target up view_height"); frame 0 is the untimed warm-up, so a run times
 * 1 .. cameras - 1 frames. */
#ifndef PEER_CAMERAS_H
#define PEER_CAMERAS_H

#include <stdio.h>

#define PEER_CAMERAS_MAX 400

/* The cameras of the open file F (named PATH), up to PEER_CAMERAS_MAX; the count, or -1
 * after one line on stderr ("PROG: PATH: camera N: problem") for a line that is not ten
 * numbers or one camera too many. */
static inline int peer_cameras_read(const char *prog, FILE *f, const char *path, double cam[][10])
{
    int n = 0;
    for (;;) {
        double c[10];
        int got = fscanf(f, "%lf %lf %lf %lf %lf %lf %lf %lf %lf %lf", &c[0], &c[1], &c[2], &c[3], &c[4], &c[5], &c[6],
                         &c[7], &c[8], &c[9]);
        if (got == EOF)
            return n;
        if (got != 10 || n == PEER_CAMERAS_MAX) {
            fprintf(stderr, "%s: %s: camera %d: %s\n", prog, path, n + 1,
                    got != 10 ? "not 10 numbers" : "more cameras than the 400 a case may hold");
            return -1;
        }
        for (int k = 0; k < 10; k++)
            cam[n][k] = c[k];
        n++;
    }
}

/* 0 when FRAMES timed frames fit NCAM cameras of case CS, else one line on stderr
 * ("PROG: OPT FRAMES: CS.cam has ...") and -1. */
static inline int peer_frames_check(const char *prog, const char *opt, int frames, const char *cs, int ncam)
{
    if (frames >= 1 && frames <= ncam - 1)
        return 0;
    fprintf(stderr, "%s: %s %d: %s.cam has %d cameras (a warm-up frame and 1..%d timed)\n", prog, opt, frames, cs, ncam,
            ncam - 1);
    return -1;
}

#endif
