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

void sf_chip_directed_px(uint32_t max, long k, int front, uint32_t px[SF_LANES])
{
    const uint32_t e[5] = {0, 1, max / 2, max - 1, max};
    long c = k % 625;
    uint32_t fc = e[c % 5], ft = e[(c / 5) % 5], kc = e[(c / 25) % 5], kt = e[(c / 125) % 5];
    if (front) {
        px[0] = fc; px[1] = kc; px[2] = max - ft; px[3] = ft;
    } else {
        px[0] = kc; px[1] = fc; px[2] = max - kt; px[3] = kt;
    }
}

int sf_chip_latency(int w, int mul_levels) { return pipe_stages(w, mul_levels) + 3; }

int sf_chip_out_depth_min(int w, int mul_levels) { return pipe_stages(w, mul_levels) + 2; }

/* ---- cycle-accurate model: one C statement group per always block of the RTL ---- */

int sf_chip_cyc_init(sf_chip_cyc *c, sf_chip_cfg cfg, int mul_levels, int out_depth, sf_err *err)
{
    memset(c, 0, sizeof *c);
    if (cfg.w < SF_W_MIN || cfg.w > SF_W_MAX)
        return sf_err_set(err, "W=%d: lane width must be %d..%d", cfg.w, SF_W_MIN, SF_W_MAX);
    if (mul_levels < 1)
        return sf_err_set(err, "MUL_LEVELS=%d: must be >= 1", mul_levels);
    if (out_depth < 0 || out_depth > SF_CHIP_CYC_MAX)
        return sf_err_set(err, "OUT_DEPTH=%d: the model holds 0..%d", out_depth, SF_CHIP_CYC_MAX);
    c->cfg = cfg;
    c->pipe_stages = pipe_stages(cfg.w, mul_levels);
    c->out_depth = out_depth ? out_depth : sf_chip_out_depth_min(cfg.w, mul_levels);
    c->cap = c->out_depth + 1;
    return 0;
}

void sf_chip_cyc_eval(const sf_chip_cyc *c, const sf_chip_in *in, sf_chip_out *out)
{
    out->a_ready = c->skid[0].s_ready && !in->rst;
    out->b_ready = c->skid[1].s_ready && !in->rst;
    out->m_valid = c->m_valid && !in->rst;
    out->m = c->m;
    out->stat_sat = c->sat;
    out->stat_sync_err = c->sync_err;
}

/* sf_skid.v: s_ready_next = m_ready || (!temp_valid && (!m_valid || !s_valid)). */
static void skid_step(sf_chip_skid *k, int s_valid, const sf_chip_beat *s, int m_ready)
{
    int s_ready_early = m_ready || (!k->t_valid && (!k->m_valid || !s_valid));
    if (k->s_ready) {
        if (m_ready || !k->m_valid) {
            k->m_valid = s_valid;
            k->m = *s;
        } else {
            k->t_valid = s_valid;
            k->t = *s;
        }
    } else if (m_ready) {
        k->m_valid = k->t_valid;
        k->t_valid = 0;
        k->m = k->t;
    }
    k->s_ready = s_ready_early;
}

void sf_chip_cyc_step(sf_chip_cyc *c, const sf_chip_in *in)
{
    const sf_chip_beat *a = &c->skid[0].m, *b = &c->skid[1].m;
    int av = c->skid[0].m_valid, bv = c->skid[1].m_valid;

    /* The join and the drops (combinational in the RTL). */
    int a_ok = av && (c->in_frame[0] || a->user);
    int b_ok = bv && (c->in_frame[1] || b->user);
    int join = a_ok && b_ok && c->occ < c->cap;
    int a_pop = join || (av && !c->in_frame[0] && !a->user);
    int b_pop = join || (bv && !c->in_frame[1] && !b->user);
    int m_hs = c->m_valid && !in->rst && in->m_ready;
    int zmode = a->user ? in->cfg_zmode : c->cfg_zmode;
    int bfront = a->user ? in->cfg_b_front : c->cfg_b_front;
    int fifo_wr = c->pipe[c->pipe_stages - 1].valid;
    int fifo_rd = c->fifo_count != 0 && (!c->m_valid || in->m_ready);

    /* The beat entering S0: the whole datapath at once (the RTL spreads it over
     * the stages, the value is the same). */
    sf_chip_stage s0;
    memset(&s0, 0, sizeof s0);
    s0.valid = join;
    if (join) {
        sf_chip_pixel(a->px, b->px, bfront, zmode ? SF_MODE_Z : SF_MODE_VOLUME, c->cfg, s0.px.px, &s0.sat);
        s0.px.user = a->user;
        s0.px.last = a->last;
    }

    /* Last stage: the saturating add's clip bits are registered beside the beat
     * entering the FIFO-write register (sat_lanes_reg), and set the sticky flag one
     * edge later. */
    const sf_chip_stage *v_end = &c->pipe[c->pipe_stages - 2];
    if (c->sat_pending)
        c->sat = 1;
    c->sat_pending = v_end->valid && v_end->sat;

    /* Output FIFO and register (read before write: the RTL reads the old word). */
    if (fifo_rd) {
        c->m = c->fifo[c->fifo_head];
        c->fifo_head = (c->fifo_head + 1) % c->out_depth;
        c->fifo_count--;
    }
    if (fifo_wr) {
        c->fifo[(c->fifo_head + c->fifo_count) % c->out_depth] = c->pipe[c->pipe_stages - 1].px;
        c->fifo_count++;
    }
    if (fifo_rd)
        c->m_valid = 1;
    else if (in->m_ready)
        c->m_valid = 0;

    for (int k = c->pipe_stages - 1; k > 0; k--)
        c->pipe[k] = c->pipe[k - 1];
    c->pipe[0] = s0;

    /* Join control state. */
    c->occ += join - m_hs;
    if (join && a->user) {
        c->cfg_zmode = in->cfg_zmode;
        c->cfg_b_front = in->cfg_b_front;
    }
    if (join) {
        c->in_frame[0] = c->in_frame[1] = 1;
        if (a->user != b->user || a->last != b->last)
            c->sync_err = 1;
    }

    /* The skids last: a_pop/b_pop above read their registers before this edge. */
    skid_step(&c->skid[0], in->a_valid, &in->a, a_pop);
    skid_step(&c->skid[1], in->b_valid, &in->b, b_pop);

    if (in->rst) {
        for (int i = 0; i < 2; i++)
            c->skid[i].s_ready = c->skid[i].m_valid = c->skid[i].t_valid = 0;
        for (int k = 0; k < c->pipe_stages; k++)
            c->pipe[k].valid = 0;
        c->sat = 0;
        c->sat_pending = 0;
        c->fifo_head = c->fifo_count = 0;
        c->m_valid = 0;
        c->occ = 0;
        c->in_frame[0] = c->in_frame[1] = 0;
        c->cfg_zmode = c->cfg_b_front = 0;
        c->sync_err = 0;
    }
}
