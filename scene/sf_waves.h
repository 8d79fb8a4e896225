/* sf_waves.h — the wave dump of a simulated scene (docs/sim.md, "Waves"): which pixel
 * window to dump when none is given, and what the GTKWave save file opens on.
 *
 * The default window is where the tree is busy with real pixels: the first image row
 * with at least half as many non-identity root pixels as the busiest row, from its
 * first such pixel to the end of the next row. The save file shows the leaf with the
 * most non-identity pixels in that window, its chip and the root, opening a few clocks
 * before the window's first root beat, with the marker on it.
 */
#ifndef SF_WAVES_H
#define SF_WAVES_H

#include "sf_err.h"
#include "sf_frame.h"
#include "sf_pipeline.h"
#include "sf_rtl.h"

/* The default window x0, y0, x1, y1 (half-open; rows y0 and y0 + 1 at most) of a root
 * frame; an all-identity frame gives its middle row. */
void sf_waves_default_window(const sf_frame *root, int window[4]);

/* After a traced run: the dump as VCD when vcd (fst2vcd, from GTKWave; the FST is
 * removed), and the GTKWave save file out_dir/waves.gtkw, also save_copy (when not
 * NULL, e.g. sim/<scene>.gtkw) so that `gtkwave save_copy` opens it. window is the
 * dumped pixel window; rr the harness's report (its trace times). */
int sf_waves_write(const sf_pipeline *r, const sf_rtl_result *rr, const char *trace, int vcd, const int window[4],
                   const char *out_dir, const char *save_copy, sf_err *err);

#endif
