/* sf_gtkw.h — a GTKWave save file for a wave dump of the chip tree (docs/sim.md,
 * "Waves").
 *
 * The tree netlist (semiframe treegen) names chip c u_chip<c>, in preorder, so chip 0
 * is the root. The save file shows, one group each: one leaf's stream (an input of its
 * chip), that chip's other input (closed), its output, the root's output, then closed
 * groups with the chip's frame header (SOF, mode, front bit, tag and path of its input
 * a) and the status flags. Every stream shows tvalid, tready, tlast and SOF, then its
 * four lanes split and named R, G, B and T (or Z in Z mode), in hex. It opens at a
 * chosen time with the marker on a chosen beat, zoomed so that each beat's lanes are
 * readable, in a 1400x960 window (a 1920x1080 screen).
 */
#ifndef SF_GTKW_H
#define SF_GTKW_H

#include "sf_arith.h"
#include "sf_err.h"
#include "sf_kd.h"

typedef struct sf_gtkw_view {
    const char *dumpfile; /* written into the save file as is (absolute, or relative to
                           * where gtkwave is started) */
    const char *title;    /* a comment line */
    int w;                /* lane width: tdata is 4*w bits */
    int tag_w;            /* the chips' frame tag bits */
    sf_mode mode;         /* names the fourth lane T or Z */
    int leaf;             /* kd leaf index whose stream and chip are shown */
    long long t_view;     /* dump time at the window's left edge; < 0: the dump's start */
    long long t_marker;   /* dump time of the marker; < 0: none */
} sf_gtkw_view;

/* Write the save file to path. */
int sf_gtkw_write(const char *path, const sf_kd *kd, const sf_gtkw_view *v, sf_err *err);

/* GTKWave's zoom level at which one clock (two dump time units) is px_per_clock
 * pixels wide. */
double sf_gtkw_zoom(double px_per_clock);

#endif
