/* test_chip_model.c — the chip's two C models agree, under ASan/UBSan, without Verilator
 * (cmodel/sf_chip.h; docs/chip.md).
 *
 * The cycle-accurate model (sf_chip_cyc) is what vectors are made from; the
 * stream-level model (sf_chip_step) is what the benches predict beats with. Here random
 * traffic — gaps on both inputs, backpressure, every frame with its own configuration
 * and tag in its SOF beat (garbage in those bits of the other beats), resets in
 * mid-frame while the sources go on (the inputs come back a frame apart), frames of
 * different lengths on the two inputs, every W 8..24, both ROUND, MUL_LEVELS 1..3,
 * several OUT_DEPTHs, TAG_W 1, 2 and 4 —
 * goes through the cycle model, and its output beats and flags must equal what the
 * stream-level model makes of the beats the cycle model accepted. Also: the cycle
 * model's latency and full-rate throughput equal sf_chip_latency() and 1 pixel per
 * clock, and sf_chip_cyc_init rejects bad parameters naming them. The RTL itself is
 * checked against both models by `make test-chip`.
 *
 * Can fail: the same comparison against a stream model with the other rounding, and
 * the latency check against LATENCY + 1, must report differences.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sf_check.h"
#include "sf_arith.h"
#include "sf_chip.h"
#include "sf_randframe.h"

/* the project's generator (splitmix64, cmodel/sf_randframe.c) */
static uint64_t rng_next(uint64_t *s) { return sf_rand_next(s); }
static int chance(uint64_t *s, unsigned pct) { return rng_next(s) % 100 < pct; }

#define QN 64

typedef struct q {
    sf_chip_beat b[QN];
    int head, n;
} q;

static void q_push(q *x, const sf_chip_beat *b)
{
    if (x->n < QN)
        x->b[(x->head + x->n++) % QN] = *b;
}

typedef struct result {
    long out, mism, flags_bad;
} result;

/* The chip's output beat m against the next expected one (the head of qe, which it
 * then drops): a difference, or a beat when none is expected, is one mismatch. */
static void check_beat(q *qe, const sf_chip_beat *m, result *r)
{
    if (!qe->n) {
        r->mism++;
        return;
    }
    const sf_chip_beat *e = &qe->b[qe->head];
    int bad = e->user != m->user || e->last != m->last;
    for (int l = 0; l < SF_LANES; l++)
        bad |= e->px[l] != m->px[l];
    r->mism += bad;
    qe->head = (qe->head + 1) % QN;
    qe->n--;
}

/* The next beat of input i's source: frames of fw x fh (b's lines one pixel longer in
 * some stretches), each frame's SOF carrying its own configuration and its frame number
 * as tag; random bits where tuser has no meaning. The sources are never reset. */
typedef struct source {
    int x, y;
    unsigned frame;
} source;

static void next_beat(source *src, int i, long t, int tag_w, uint32_t m, uint64_t *s, sf_chip_beat *b)
{
    const int fw = 5, fh = 3;
    for (int l = 0; l < SF_LANES; l++) {
        uint32_t k = (uint32_t)(rng_next(s) % 8);
        b->px[l] = k == 0 ? 0 : k == 1 ? m : (uint32_t)(rng_next(s) % ((uint64_t)m + 1));
    }
    int wi = fw + (i == 1 && (t / 3000) % 3 == 2);
    int sof = src->x == 0 && src->y == 0;
    uint64_t h = rng_next(s);
    if (sof) /* the frame's own mode and front bit, its tag */
        b->user = sf_tuser(1, (int)(h & 1), (int)(h >> 1 & 1), src->frame, tag_w, h >> 8 & 0xff);
    else /* not a SOF: bits 1 and up mean nothing and are random */
        b->user = h & ~1ull;
    b->last = src->x == wi - 1;
    if (++src->x == wi) {
        src->x = 0;
        if (++src->y == fh) {
            src->y = 0;
            src->frame++;
        }
    }
}

static void pop(q *x)
{
    x->head = (x->head + 1) % QN;
    x->n--;
}

/* One run: the cycle model under random traffic against the stream model. */
static result run(int w, int round, int ml, int od, int tag_w, int model_round, int model_tag_w, int zmode_only,
                  uint64_t seed, long cycles)
{
    result r = {0, 0, 0};
    sf_chip_cyc c;
    sf_err err;
    if (sf_chip_cyc_init(&c, (sf_chip_cfg){w, round}, ml, od, tag_w, &err)) {
        r.mism = -1;
        return r;
    }
    sf_chip_state st;
    sf_chip_reset(&st, (sf_chip_cfg){w, model_round}, model_tag_w);
    q qa = {0}, qb = {0}, qe = {0};
    uint32_t m = sf_max(w);
    uint64_t s = seed;
    sf_chip_in in;
    memset(&in, 0, sizeof in);
    source src[2] = {{0, 0, 0}, {0, 0, 0}};
    for (long t = 0; t < cycles; t++) {
        in.rst = t < 2 || (t % 997) == 500;
        for (int i = 0; i < 2; i++) {
            int *v = i ? &in.b_valid : &in.a_valid;
            sf_chip_beat *b = i ? &in.b : &in.a;
            if (!*v && !chance(&s, 30)) {
                *v = 1;
                next_beat(&src[i], i, t, tag_w, m, &s, b);
                if (zmode_only >= 0 && sf_tuser_sof(b->user)) /* the rounding canary: volume mode */
                    b->user &= ~2ull;
            }
        }
        in.m_ready = !chance(&s, 30);
        sf_chip_out o;
        sf_chip_cyc_eval(&c, &in, &o);
        if (o.m_valid && in.m_ready) {
            r.out++;
            check_beat(&qe, &o.m, &r);
        }
        int a_hs = in.a_valid && o.a_ready, b_hs = in.b_valid && o.b_ready;
        if (a_hs)
            q_push(&qa, &in.a);
        if (b_hs)
            q_push(&qb, &in.b);
        if ((o.stat_sat && !st.sat) || (o.stat_sync_err && !st.sync_err) || (o.stat_drop && !st.dropped))
            r.flags_bad++;
        sf_chip_cyc_step(&c, &in); /* the edge sees this cycle's inputs */
        if (a_hs)
            in.a_valid = 0;
        if (b_hs)
            in.b_valid = 0;
        if (in.rst) {
            qa.n = qb.n = qe.n = 0;
            sf_chip_reset(&st, st.cfg, model_tag_w);
            continue;
        }
        for (;;) {
            sf_chip_beat e;
            int act = sf_chip_step(&st, qa.n ? &qa.b[qa.head] : NULL, qb.n ? &qb.b[qb.head] : NULL, &e);
            if (!act)
                break;
            if (act & SF_CHIP_JOINED)
                q_push(&qe, &e);
            if (act & SF_CHIP_POP_A)
                pop(&qa);
            if (act & SF_CHIP_POP_B)
                pop(&qb);
        }
    }
    /* Drain (a throttled chip needs many cycles a beat), then the flags must agree. */
    memset(&in, 0, sizeof in);
    in.m_ready = 1;
    for (int k = 0; k < 64 || (qe.n && k < 20000); k++) {
        sf_chip_out o;
        sf_chip_cyc_eval(&c, &in, &o);
        if (o.m_valid) {
            r.out++;
            check_beat(&qe, &o.m, &r);
        }
        sf_chip_cyc_step(&c, &in);
    }
    sf_chip_out o;
    sf_chip_cyc_eval(&c, &in, &o);
    r.mism += qe.n;
    if (o.stat_sat != st.sat || o.stat_sync_err != st.sync_err || o.stat_drop != st.dropped)
        r.flags_bad++;
    return r;
}

/* Cycles from a pair accepted on both inputs to its output, and the output rate of a
 * long unstalled stream. */
static void measure(int w, int ml, int od, int *latency, double *rate)
{
    sf_chip_cyc c;
    sf_err err;
    sf_chip_cyc_init(&c, (sf_chip_cfg){w, 1}, ml, od, SF_TAG_W_DEFAULT, &err);
    sf_chip_in in;
    memset(&in, 0, sizeof in);
    in.rst = 1;
    sf_chip_cyc_step(&c, &in);
    in.rst = 0;
    in.a_valid = in.b_valid = in.m_ready = 1;
    in.a.user = in.b.user = 1;
    long first_in = -1, first_out = -1, last_out = -1, outs = 0;
    const long n = 4000;
    for (long t = 0; t < n + 100; t++) {
        sf_chip_out o;
        sf_chip_cyc_eval(&c, &in, &o);
        if (o.m_valid) {
            if (first_out < 0)
                first_out = t;
            last_out = t;
            outs++;
        }
        if (o.a_ready && first_in < 0)
            first_in = t;
        sf_chip_cyc_step(&c, &in);
        if (o.a_ready)
            in.a.user = in.b.user = 0;
    }
    *latency = (int)(first_out - first_in);
    *rate = (double)outs / (double)(last_out - first_out + 1);
}

int main(void)
{
    /* Parameter errors name the parameter; good parameters pass. */
    sf_chip_cyc c;
    sf_err err;
    struct {
        int w, ml, od, tag_w;
        const char *name;
    } bad[] = {{7, 1, 0, 4, "W=7"}, {25, 1, 0, 4, "W=25"}, {16, 0, 0, 4, "MUL_LEVELS=0"},
               {16, 1, -1, 4, "OUT_DEPTH=-1"}, {16, 1, SF_CHIP_CYC_MAX + 1, 4, "OUT_DEPTH="},
               {16, 1, 0, 0, "TAG_W=0"}, {16, 1, 0, 17, "TAG_W=17"}};
    int nbad = 0;
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        err.msg[0] = 0;
        int rc = sf_chip_cyc_init(&c, (sf_chip_cfg){bad[i].w, 1}, bad[i].ml, bad[i].od, bad[i].tag_w, &err);
        nbad += rc == -1 && strstr(err.msg, bad[i].name) == err.msg;
    }
    int good = sf_chip_cyc_init(&c, (sf_chip_cfg){16, 1}, 1, 0, 4, &err) == 0 &&
               sf_chip_cyc_init(&c, (sf_chip_cfg){8, 0}, 3, SF_CHIP_CYC_MAX, 1, &err) == 0;
    check(nbad == 7 && good, "chip model init", "%d of 7 bad parameter sets rejected naming the parameter; "
                                                "good ones accepted: %d", nbad, good);

    /* Latency and rate, every W, MUL_LEVELS 1..3. */
    int lat_bad = 0, rate_bad = 0, canary = 0, n = 0;
    for (int w = 8; w <= 24; w++)
        for (int ml = 1; ml <= 3; ml++) {
            int lat;
            double rate;
            measure(w, ml, 0, &lat, &rate);
            lat_bad += lat != sf_chip_latency(w, ml);
            canary += lat != sf_chip_latency(w, ml) + 1;
            rate_bad += rate != 1.0;
            n++;
        }
    check(lat_bad == 0 && rate_bad == 0, "chip model latency",
          "%d configurations: %d with latency != sf_chip_latency(), %d below 1 pixel/clock", n, lat_bad,
          rate_bad);
    check(canary == n, "chip model latency canary", "LATENCY+1 rejected in %d of %d configurations", canary, n);
    int lat;
    double rate;
    measure(16, 1, 3, &lat, &rate);
    check(rate < 0.9, "chip model throttle", "OUT_DEPTH=3 below full-rate depth: %.3f pixels/clock (< 0.9)",
          rate);

    /* The two models agree on random traffic. */
    long runs = 0, beats = 0, mism = 0, flags = 0, wrong = 0, wrong_runs = 0, tag_wrong = 0, tag_runs = 0;
    const int ods[] = {0, 1, 3, 12};
    for (int w = 8; w <= 24; w += 4)
        for (int round = 0; round <= 1; round++)
            for (int ml = 1; ml <= 3; ml++)
                for (int k = 0; k < 4; k++) {
                    uint64_t seed = (uint64_t)(w * 1000 + round * 100 + ml * 10 + k);
                    int tag_w = k == 1 ? 1 : k == 2 ? 2 : SF_TAG_W_DEFAULT;
                    result r = run(w, round, ml, ods[k], tag_w, round, tag_w, -1, seed, 12000);
                    runs++;
                    beats += r.out;
                    mism += r.mism;
                    flags += r.flags_bad;
                    if (k == 0) {
                        result x = run(w, round, ml, ods[k], tag_w, !round, tag_w, 0, seed, 4000);
                        wrong += x.mism > 0;
                        wrong_runs++;
                        /* a model that compares one tag bit where the chip compares four
                         * pairs different frames after a reset far apart */
                        result y = run(w, round, ml, ods[k], SF_TAG_W_DEFAULT, round, 1, -1, seed, 12000);
                        tag_wrong += y.mism > 0 || y.flags_bad > 0;
                        tag_runs++;
                    }
                }
    check(mism == 0 && flags == 0 && beats > 100000, "chip models agree",
          "%ld runs, %ld output beats of the cycle model: %ld differ from the stream model, %ld flag errors",
          runs, beats, mism, flags);
    check(wrong == wrong_runs, "chip models canary",
          "a stream model with the other rounding differs in %ld of %ld runs (must be all)", wrong, wrong_runs);
    check(tag_wrong > 0, "chip models tag canary",
          "a stream model comparing 1 tag bit where the chip compares 4 differs in %ld of %ld runs", tag_wrong,
          tag_runs);
    return check_exit();
}
