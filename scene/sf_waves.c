/* sf_waves.c — the wave dump's window and save file (see sf_waves.h). */
#include "sf_waves.h"

#include <stdio.h>
#include <stdlib.h>

#include "sf_chip.h"
#include "sf_gtkw.h"
#include "sf_run.h"

/* Clocks shown before the window's first root beat when the save file opens. */
#define LEAD_CLOCKS 6

static int is_identity(const uint32_t *p, uint32_t max) { return !p[0] && !p[1] && !p[2] && p[3] == max; }

/* Non-identity pixels of f in root pixels [first, last]. */
static long busy(const sf_frame *f, long first, long last)
{
    uint32_t max = sf_max(f->w);
    long n = 0;
    for (long i = first; i <= last; i++)
        n += !is_identity(f->px + (size_t)i * SF_LANES, max);
    return n;
}

void sf_waves_default_window(const sf_frame *root, int window[4])
{
    int wd = root->width, ht = root->height, best = 0, y0 = -1;
    int *count = calloc((size_t)ht, sizeof *count);
    for (int y = 0; count && y < ht; y++) {
        count[y] = (int)busy(root, (long)y * wd, (long)y * wd + wd - 1);
        if (count[y] > best)
            best = count[y];
    }
    for (int y = 0; count && best > 0 && y < ht && y0 < 0; y++)
        if (2 * count[y] >= best)
            y0 = y;
    free(count);
    if (y0 < 0) {
        window[0] = 0, window[1] = ht / 2, window[2] = wd, window[3] = ht / 2 + 1;
        return;
    }
    uint32_t max = sf_max(root->w);
    int x0 = 0;
    while (is_identity(root->px + ((size_t)y0 * wd + x0) * SF_LANES, max))
        x0++;
    window[0] = x0, window[1] = y0, window[2] = wd, window[3] = y0 + 2 <= ht ? y0 + 2 : ht;
}

/* The leaf of kd with the most non-identity pixels in the window's root pixels. */
static int busiest_leaf(const sf_pipeline *r, long first, long last)
{
    const sf_frame **leaves = calloc((size_t)r->kd.nleaves, sizeof *leaves);
    if (!leaves)
        return 0;
    sf_pipeline_leaves(r, &r->kd, leaves);
    int best = 0;
    long most = -1;
    for (int i = 0; i < r->kd.nleaves; i++) {
        long n = busy(leaves[i], first, last);
        if (n > most)
            most = n, best = i;
    }
    free(leaves);
    return best;
}

int sf_waves_write(const sf_pipeline *r, const sf_rtl_result *rr, const char *trace, int vcd, const int window[4],
                   const char *out_dir, const char *save_copy, sf_err *err)
{
    char dump[4400], gtkw[4400], title[512];
    snprintf(dump, sizeof dump, "%s", trace);
    if (vcd) {
        snprintf(dump, sizeof dump, "%.4000s/waves.vcd", out_dir);
        char *argv[] = {"fst2vcd", "-f", (char *)trace, "-o", dump, NULL};
        char out[256];
        if (sf_run_cmd(argv, NULL, out, sizeof out) != 0)
            return sf_err_set(err, "%s: fst2vcd (GTKWave) failed to convert %s", dump, trace);
        remove(trace);
    }
    int x0 = window[0], y0 = window[1], x1 = window[2], y1 = window[3];
    long first = (long)y0 * r->sc.width + x0, last = (long)(y1 - 1) * r->sc.width + x1 - 1;
    snprintf(title, sizeof title, "scene %s, pixels x %d..%d, y %d..%d (root pixels %ld..%ld), W=%d", r->sc.name, x0,
             x1 - 1, y0, y1 - 1, first, last, r->cfg.w);
    long long t_view = rr->trace_root_time >= 0 ? rr->trace_root_time - 2 * LEAD_CLOCKS : rr->trace_start_time;
    if (t_view < rr->trace_start_time)
        t_view = rr->trace_start_time;
    sf_gtkw_view v = {.dumpfile = dump, .title = title, .w = r->cfg.w, .tag_w = SF_TAG_W_DEFAULT,
                      .mode = r->mode, .leaf = busiest_leaf(r, first, last), .t_view = t_view,
                      .t_marker = rr->trace_root_time};
    snprintf(gtkw, sizeof gtkw, "%.4000s/waves.gtkw", out_dir);
    if (sf_gtkw_write(gtkw, &r->kd, &v, err))
        return -1;
    if (save_copy && sf_gtkw_write(save_copy, &r->kd, &v, err))
        return -1;
    return 0;
}
