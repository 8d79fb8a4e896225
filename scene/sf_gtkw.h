/* sf_gtkw.h — a GTKWave save file for a wave dump of the chip tree (docs/sim.md,
 * "Waves").
 *
 * The tree netlist (semiframe treegen) names chip c u_chip<c>, in preorder, so
 * chip 0 is the root and the last chip has two leaves as inputs. The save file
 * opens on: the clock and reset; a leaf stream (the last chip's input a); one
 * node's two inputs and output with their handshakes and its configuration (the
 * root's low child, or the root); the root output; the status flags. One group
 * each, data buses in hex, handshake bits in binary.
 */
#ifndef SF_GTKW_H
#define SF_GTKW_H

#include "sf_err.h"
#include "sf_kd.h"

/* Write path. dumpfile is written into the save file as is (give it relative to
 * where gtkwave will be started, or pass the dump on gtkwave's command line);
 * w is the lane width (tdata is 4*w bits); title goes into a comment. */
int sf_gtkw_write(const char *path, const char *dumpfile, const sf_kd *kd, int w, const char *title, sf_err *err);

#endif
