/* sf_chip.c — stream-level C model of one chip (see sf_chip.h); the pixel
 * arithmetic itself is sf_chip_pixel() in sf_arith.h, called, never repeated. */
#include "sf_chip.h"

#include <string.h>

void sf_chip_reset(sf_chip_state *s, sf_chip_cfg cfg)
{
    memset(s, 0, sizeof *s);
    s->cfg = cfg;
    s->mode = SF_MODE_VOLUME;
}

int sf_chip_drops(const sf_chip_state *s, int in, const sf_chip_beat *b)
{
    return !s->in_frame[in ? 1 : 0] && !b->user;
}

void sf_chip_join(sf_chip_state *s, const sf_chip_beat *a, const sf_chip_beat *b, int cfg_zmode,
                  int cfg_b_front, sf_chip_beat *out)
{
    if (a->user) {
        s->mode = cfg_zmode ? SF_MODE_Z : SF_MODE_VOLUME;
        s->b_front = cfg_b_front ? 1 : 0;
    }
    s->in_frame[0] = s->in_frame[1] = 1;
    if (a->user != b->user || a->last != b->last)
        s->sync_err = 1;
    sf_chip_pixel(a->px, b->px, s->b_front, s->mode, s->cfg, out->px, &s->sat);
    out->user = a->user;
    out->last = a->last;
}

/* Mirrors rtl/sf_comp.v: MUL_LATENCY = ceil(ceil(log2 W) / MUL_LEVELS) + 2,
 * PIPE_STAGES = MUL_LATENCY + 2, LATENCY = PIPE_STAGES + 3,
 * OUT_DEPTH_MIN = PIPE_STAGES + 2. */
static int pipe_stages(int w, int mul_levels)
{
    int nl = 0;
    while ((1 << nl) < w)
        nl++;
    if (mul_levels < 1)
        mul_levels = 1;
    return (nl + mul_levels - 1) / mul_levels + 2 + 2;
}

int sf_chip_latency(int w, int mul_levels) { return pipe_stages(w, mul_levels) + 3; }

int sf_chip_out_depth_min(int w, int mul_levels) { return pipe_stages(w, mul_levels) + 2; }
