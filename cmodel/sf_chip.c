/* sf_chip.c — stream-level C model of one chip (see sf_chip.h); the pixel
 * arithmetic itself is sf_chip_pixel() in sf_arith.h, called, never repeated. */
#include "sf_chip.h"

#include <string.h>

void sf_chip_reset(sf_chip_state *s, sf_chip_cfg cfg, int tag_w)
{
    memset(s, 0, sizeof *s);
    s->cfg = cfg;
    s->tag_w = tag_w;
    s->mode = SF_MODE_VOLUME;
    s->drop[0] = s->drop[1] = 1;
}

/* The join's decision on two heads (av, bv: present), as rtl/sf_comp.v computes it:
 * which heads it skips (in their drop state and no SOF), pairs, or drops to realign. */
typedef struct decision {
    int a_skip, b_skip, pair, a_resync, b_resync;
} decision;

static decision decide(const int drop[2], int tag_w, int av, const sf_chip_beat *a, int bv, const sf_chip_beat *b)
{
    decision d;
    int asof = av && sf_tuser_sof(a->user), bsof = bv && sf_tuser_sof(b->user);
    d.a_skip = av && drop[0] && !asof;
    d.b_skip = bv && drop[1] && !bsof;
    int heads = av && bv && !d.a_skip && !d.b_skip;
    int teq = heads && sf_tuser_tag(a->user, tag_w) == sf_tuser_tag(b->user, tag_w);
    int a_newer = heads && sf_tag_newer(sf_tuser_tag(a->user, tag_w), sf_tuser_tag(b->user, tag_w), tag_w);
    d.pair = heads && asof == bsof && (!asof || teq);
    d.a_resync = heads && (asof ? (bsof && !teq && !a_newer) : bsof);
    d.b_resync = heads && (bsof ? (asof && !teq && a_newer) : asof);
    return d;
}

int sf_chip_step(sf_chip_state *s, const sf_chip_beat *a, const sf_chip_beat *b, sf_chip_beat *out)
{
    decision d = decide(s->drop, s->tag_w, a != NULL, a, b != NULL, b);
    int act = (d.a_skip || d.a_resync ? SF_CHIP_POP_A : 0) | (d.b_skip || d.b_resync ? SF_CHIP_POP_B : 0);
    if (d.a_resync)
        s->drop[0] = 1;
    if (d.b_resync)
        s->drop[1] = 1;
    s->sync_err |= d.a_resync || d.b_resync;
    s->dropped |= d.a_skip || d.b_skip || d.a_resync || d.b_resync;
    if (!d.pair)
        return act;
    if (sf_tuser_sof(a->user)) {
        s->mode = sf_tuser_zmode(a->user) ? SF_MODE_Z : SF_MODE_VOLUME;
        s->b_front = sf_tuser_b_front(a->user);
    }
    s->drop[0] = s->drop[1] = 0;
    s->sync_err |= a->last != b->last;
    sf_chip_pixel(a->px, b->px, s->b_front, s->mode, s->cfg, out->px, &s->sat);
    out->user = a->user;
    out->last = a->last;
    return SF_CHIP_POP_A | SF_CHIP_POP_B | SF_CHIP_JOINED;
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

int sf_chip_cyc_init(sf_chip_cyc *c, sf_chip_cfg cfg, int mul_levels, int out_depth, int tag_w, sf_err *err)
{
    memset(c, 0, sizeof *c);
    if (tag_w < 1 || tag_w > 16)
        return sf_err_set(err, "TAG_W=%d: must be 1..16", tag_w);
    if (cfg.w < SF_W_MIN || cfg.w > SF_W_MAX)
        return sf_err_set(err, "W=%d: lane width must be %d..%d", cfg.w, SF_W_MIN, SF_W_MAX);
    if (mul_levels < 1)
        return sf_err_set(err, "MUL_LEVELS=%d: must be >= 1", mul_levels);
    if (out_depth < 0 || out_depth > SF_CHIP_CYC_MAX)
        return sf_err_set(err, "OUT_DEPTH=%d: the model holds 0..%d", out_depth, SF_CHIP_CYC_MAX);
    c->cfg = cfg;
    c->tag_w = tag_w;
    c->pipe_stages = pipe_stages(cfg.w, mul_levels);
    c->out_depth = out_depth ? out_depth : sf_chip_out_depth_min(cfg.w, mul_levels);
    c->cap = c->out_depth + 1;
    c->drop[0] = c->drop[1] = 1; /* the state a reset leaves */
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
    out->stat_drop = c->dropped;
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
    decision d = decide(c->drop, c->tag_w, av, a, bv, b);
    int join = d.pair && c->occ < c->cap;
    int a_pop = join || d.a_skip || d.a_resync;
    int b_pop = join || d.b_skip || d.b_resync;
    int m_hs = c->m_valid && !in->rst && in->m_ready;
    int asof = sf_tuser_sof(a->user);
    int zmode = asof ? sf_tuser_zmode(a->user) : c->cfg_zmode;
    int bfront = asof ? sf_tuser_b_front(a->user) : c->cfg_b_front;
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
    if (join && asof) {
        c->cfg_zmode = sf_tuser_zmode(a->user);
        c->cfg_b_front = sf_tuser_b_front(a->user);
    }
    c->drop[0] = (c->drop[0] || d.a_resync) && !join;
    c->drop[1] = (c->drop[1] || d.b_resync) && !join;
    c->sync_err |= d.a_resync || d.b_resync || (join && a->last != b->last);
    c->dropped |= d.a_skip || d.b_skip || d.a_resync || d.b_resync;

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
        c->drop[0] = c->drop[1] = 1;
        c->cfg_zmode = c->cfg_b_front = 0;
        c->sync_err = c->dropped = 0;
    }
}
