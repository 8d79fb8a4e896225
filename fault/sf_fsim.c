/* sf_fsim.c — parallel-fault sequential fault simulation (see sf_fsim.h). */
#include "sf_fsim.h"

#include <pthread.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sf_clock.h"
#include "sf_tern.h"

/* What every thread reads: the set's inputs and expected outputs per cycle, as nets. */
typedef struct shared {
    const sf_net *n;
    const sf_flist *fl;
    long cycles;
    uint8_t *pi;  /* pi[c * npi + i]: 0, 1, 2 (x) */
    int8_t *exp;  /* exp[c * npo + i]: 0, 1, -1 (not compared) */
    sf_fsim_result *r;
    /* the machines of this pass: instance i is fault ifault[i] with the power-up values
     * iarena[ioff[i] .. + icnt[i]] (ff << 2 | z << 1 | o; the others X) */
    const int *ifault, *ioff, *icnt;
    const uint32_t *iarena;
    long *idet;
    unsigned char *ipot;
    const char *progress;
    atomic_long detected;
    atomic_long cycle0; /* thread 0's cycle, for the progress line */
} shared;

typedef struct pinforce {
    uint64_t m0[4], m1[4];
} pinforce;

typedef struct worker {
    shared *sh;
    int tid;
    int *faults, nf; /* fault indices (into fl->f) */
    int *inst;       /* their instances */
    int *fnet;
    uint8_t *fsa;
    uint8_t *dead;
    /* the good machine */
    uint8_t *gz, *go;  /* per net */
    uint8_t *sz, *so;  /* per flip-flop */
    /* each fault's flip-flops that differ: entries (ff << 2 | z << 1 | o) */
    int *doff, *dcnt;
    uint32_t *arena[2];
    size_t acap[2], alen[2];
    int cur;
    /* one group of 64 */
    int gid;
    uint64_t *fz, *fo;
    int *nstamp;
    int *fstamp;
    uint64_t *fm0, *fm1;
    int *gsched, *pfstamp, *pfslot;
    pinforce pf[64];
    int npf;
    int *dstamp;
    uint64_t *dm0, *dm1;
    int *pstamp;
    uint64_t *pm0, *pm1;
    int *ffdone;
    int **bucket, *bcnt;
    int *dirty, ndirty;
    int *seeds, nseeds, *seedstamp;
    int *ffchk, nffchk;
    int *pochk, npochk;
    uint32_t *lbuf[64];
    size_t lcap[64], llen[64];
    int lane_li[64];
    long long evals, fcycles;
    long good_bits, good_mismatch;
    char first_mismatch[300];
    int oom;
} worker;

static inline uint64_t bc(uint8_t b) { return (uint64_t)0 - (uint64_t)b; }

static void schedule(worker *w, int g)
{
    if (w->gsched[g] == w->gid)
        return;
    w->gsched[g] = w->gid;
    int l = w->sh->n->gate[g].level;
    w->bucket[l][w->bcnt[l]++] = g;
}

static void add_seed(worker *w, int net)
{
    if (w->seedstamp[net] == w->gid)
        return;
    w->seedstamp[net] = w->gid;
    w->seeds[w->nseeds++] = net;
}

static void mark_dirty(worker *w, int net, sf_tv v)
{
    const sf_net *n = w->sh->n;
    w->fz[net] = v.z;
    w->fo[net] = v.o;
    w->nstamp[net] = w->gid;
    w->dirty[w->ndirty++] = net;
    for (int j = n->rd_start[net]; j < n->rd_start[net + 1]; j++)
        if (n->rd[j].kind == SF_RD_GATE)
            schedule(w, n->rd[j].idx);
}

static inline sf_tv value(const worker *w, int net)
{
    if (w->nstamp[net] == w->gid)
        return (sf_tv){w->fz[net], w->fo[net]};
    return (sf_tv){bc(w->gz[net]), bc(w->go[net])};
}

static void lane_push(worker *w, int k, uint32_t e)
{
    if (w->llen[k] == w->lcap[k]) {
        size_t c = w->lcap[k] ? 2 * w->lcap[k] : 64;
        uint32_t *p = realloc(w->lbuf[k], c * sizeof *p);
        if (!p) {
            w->oom = 1;
            return;
        }
        w->lbuf[k] = p;
        w->lcap[k] = c;
    }
    w->lbuf[k][w->llen[k]++] = e;
}

/* Simulate the group of m faults (local indices w->lane_li[0..m-1]) in cycle c. */
static void run_group(worker *w, int m, long c)
{
    const sf_net *n = w->sh->n;
    const sf_flist *fl = w->sh->fl;
    w->gid++;
    w->nseeds = w->ndirty = w->nffchk = w->npochk = w->npf = 0;
    int nxt = w->cur ^ 1;
    for (int k = 0; k < m; k++) {
        int li = w->lane_li[k];
        const sf_fault *F = &fl->f[w->faults[li]];
        uint64_t bit = 1ull << k;
        if (F->kind == SF_F_STEM) {
            int net = F->net;
            if (w->fstamp[net] != w->gid) {
                w->fstamp[net] = w->gid;
                w->fm0[net] = w->fm1[net] = 0;
            }
            if (F->sa)
                w->fm1[net] |= bit;
            else
                w->fm0[net] |= bit;
            add_seed(w, net);
        } else {
            sf_reader r = n->rd[F->rd];
            if (r.kind == SF_RD_GATE) {
                int g = r.idx;
                if (w->pfstamp[g] != w->gid) {
                    w->pfstamp[g] = w->gid;
                    w->pfslot[g] = w->npf;
                    memset(&w->pf[w->npf++], 0, sizeof w->pf[0]);
                }
                pinforce *p = &w->pf[w->pfslot[g]];
                if (F->sa)
                    p->m1[r.pin] |= bit;
                else
                    p->m0[r.pin] |= bit;
                schedule(w, g);
            } else if (r.kind == SF_RD_FF) {
                int f = r.idx;
                if (w->dstamp[f] != w->gid) {
                    w->dstamp[f] = w->gid;
                    w->dm0[f] = w->dm1[f] = 0;
                    w->ffchk[w->nffchk++] = f;
                }
                if (F->sa)
                    w->dm1[f] |= bit;
                else
                    w->dm0[f] |= bit;
            } else {
                int p = r.idx;
                if (w->pstamp[p] != w->gid) {
                    w->pstamp[p] = w->gid;
                    w->pm0[p] = w->pm1[p] = 0;
                    w->pochk[w->npochk++] = p;
                }
                if (F->sa)
                    w->pm1[p] |= bit;
                else
                    w->pm0[p] |= bit;
            }
        }
        const uint32_t *d = w->arena[w->cur] + w->doff[li];
        for (int j = 0; j < w->dcnt[li]; j++) {
            int q = n->ff[d[j] >> 2].q;
            if (w->nstamp[q] != w->gid) {
                w->fz[q] = bc(w->gz[q]);
                w->fo[q] = bc(w->go[q]);
                w->nstamp[q] = w->gid;
            }
            w->fz[q] = (w->fz[q] & ~bit) | ((d[j] >> 1 & 1) ? bit : 0);
            w->fo[q] = (w->fo[q] & ~bit) | ((d[j] & 1) ? bit : 0);
            add_seed(w, q);
        }
    }
    /* the seeds: sites and differing flip-flops */
    for (int s = 0; s < w->nseeds; s++) {
        int net = w->seeds[s];
        if (n->drv_kind[net] == SF_DRV_GATE) {
            schedule(w, n->drv_idx[net]);
            continue;
        }
        sf_tv v = value(w, net);
        if (w->fstamp[net] == w->gid)
            v = sf_tv_force(v, w->fm0[net], w->fm1[net]);
        if (v.z != bc(w->gz[net]) || v.o != bc(w->go[net]))
            mark_dirty(w, net, v);
        else
            w->nstamp[net] = 0;
    }
    /* the gates, level by level */
    for (int l = 1; l <= n->maxlevel; l++) {
        int *b = w->bucket[l];
        for (int i = 0; i < w->bcnt[l]; i++) {
            int g = b[i];
            const sf_gate *G = &n->gate[g];
            sf_tv in[4];
            for (int k = 0; k < G->nin; k++)
                in[k] = value(w, G->in[k]);
            if (w->pfstamp[g] == w->gid) {
                const pinforce *p = &w->pf[w->pfslot[g]];
                for (int k = 0; k < G->nin; k++)
                    in[k] = sf_tv_force(in[k], p->m0[k], p->m1[k]);
            }
            sf_tv out = sf_tv_gate(G->type, in);
            int y = G->out;
            if (w->fstamp[y] == w->gid)
                out = sf_tv_force(out, w->fm0[y], w->fm1[y]);
            if (out.z != bc(w->gz[y]) || out.o != bc(w->go[y]))
                mark_dirty(w, y, out);
        }
        w->evals += w->bcnt[l];
        w->bcnt[l] = 0;
    }
    /* outputs */
    uint64_t lanes = m == 64 ? ~0ull : (1ull << m) - 1, det = 0, pot = 0;
    const int8_t *e = w->sh->exp + c * n->npo;
    for (int i = 0; i < w->ndirty; i++) {
        int net = w->dirty[i];
        for (int j = n->rd_start[net]; j < n->rd_start[net + 1]; j++)
            if (n->rd[j].kind == SF_RD_PO && w->pstamp[n->rd[j].idx] != w->gid) {
                w->pstamp[n->rd[j].idx] = w->gid;
                w->pm0[n->rd[j].idx] = w->pm1[n->rd[j].idx] = 0;
                w->pochk[w->npochk++] = n->rd[j].idx;
            }
    }
    for (int i = 0; i < w->npochk; i++) {
        int p = w->pochk[i];
        if (e[p] < 0)
            continue;
        sf_tv v = sf_tv_force(value(w, n->po_net[p]), w->pm0[p], w->pm1[p]);
        det |= e[p] ? v.z : v.o;
        pot |= ~(v.z | v.o);
    }
    det &= lanes;
    pot &= lanes & ~det;
    for (int k = 0; k < m; k++) {
        int ii = w->inst[w->lane_li[k]];
        if (det >> k & 1) {
            w->sh->idet[ii] = c;
            w->dead[w->lane_li[k]] = 1;
            atomic_fetch_add(&w->sh->detected, 1);
        } else if (pot >> k & 1) {
            w->sh->ipot[ii] = 1;
        }
    }
    /* next states of the live lanes */
    uint64_t live = lanes & ~det;
    for (int i = 0; i < w->ndirty; i++) {
        int net = w->dirty[i];
        for (int j = n->rd_start[net]; j < n->rd_start[net + 1]; j++)
            if (n->rd[j].kind == SF_RD_FF && w->dstamp[n->rd[j].idx] != w->gid &&
                w->ffdone[n->rd[j].idx] != w->gid) {
                w->ffdone[n->rd[j].idx] = w->gid;
                w->ffchk[w->nffchk++] = n->rd[j].idx;
            }
    }
    for (int i = 0; i < w->nffchk; i++) {
        int f = w->ffchk[i], d = n->ff[f].d;
        sf_tv v = value(w, d);
        if (w->dstamp[f] == w->gid)
            v = sf_tv_force(v, w->dm0[f], w->dm1[f]);
        uint64_t diff = ((v.z ^ bc(w->gz[d])) | (v.o ^ bc(w->go[d]))) & live;
        while (diff) {
            int k = __builtin_ctzll(diff);
            diff &= diff - 1;
            lane_push(w, k, (uint32_t)f << 2 | (uint32_t)(v.z >> k & 1) << 1 | (uint32_t)(v.o >> k & 1));
        }
    }
    for (int k = 0; k < m; k++) {
        int li = w->lane_li[k];
        size_t need = w->alen[nxt] + w->llen[k];
        if (need > w->acap[nxt]) {
            size_t cap = w->acap[nxt] ? w->acap[nxt] : 4096;
            while (cap < need)
                cap *= 2;
            uint32_t *p = realloc(w->arena[nxt], cap * sizeof *p);
            if (!p) {
                w->oom = 1;
                return;
            }
            w->arena[nxt] = p;
            w->acap[nxt] = cap;
        }
        w->doff[li] = (int)w->alen[nxt];
        w->dcnt[li] = (int)w->llen[k];
        if (w->llen[k])
            memcpy(w->arena[nxt] + w->alen[nxt], w->lbuf[k], w->llen[k] * sizeof(uint32_t));
        w->alen[nxt] += w->llen[k];
        w->llen[k] = 0;
    }
}

static void good_eval(worker *w)
{
    const sf_net *n = w->sh->n;
    uint8_t *gz = w->gz, *go = w->go;
    for (int g = 0; g < n->ngates; g++) {
        const sf_gate *G = &n->gate[g];
        sf_tv in[4];
        for (int k = 0; k < G->nin; k++)
            in[k] = (sf_tv){gz[G->in[k]], go[G->in[k]]};
        sf_tv o = sf_tv_gate(G->type, in);
        gz[G->out] = (uint8_t)(o.z & 1);
        go[G->out] = (uint8_t)(o.o & 1);
    }
}

static void *work(void *arg)
{
    worker *w = arg;
    shared *sh = w->sh;
    const sf_net *n = sh->n;
    double last = sf_now_ms();
    int *live = malloc(((size_t)w->nf + 1) * sizeof *live), nlive = w->nf;
    if (!live) {
        w->oom = 1;
        return NULL;
    }
    for (int i = 0; i < w->nf; i++)
        live[i] = i;
    for (long c = 0; c < sh->cycles && !w->oom; c++) {
        const uint8_t *pi = sh->pi + c * n->npi;
        for (int i = 0; i < n->npi; i++) {
            int net = n->pi_net[i];
            w->gz[net] = pi[i] == 0;
            w->go[net] = pi[i] == 1;
        }
        for (int f = 0; f < n->nffs; f++) {
            w->gz[n->ff[f].q] = w->sz[f];
            w->go[n->ff[f].q] = w->so[f];
        }
        good_eval(w);
        if (w->tid == 0) {
            const int8_t *e = sh->exp + c * n->npo;
            for (int p = 0; p < n->npo; p++) {
                if (e[p] < 0)
                    continue;
                w->good_bits++;
                int net = n->po_net[p];
                if (!(e[p] ? w->go[net] : w->gz[net])) {
                    if (!w->good_mismatch++) {
                        int port = 0;
                        while (port + 1 < n->nout_ports && n->out_port[port + 1].first <= p)
                            port++;
                        snprintf(w->first_mismatch, sizeof w->first_mismatch,
                                 "cycle %ld: %s bit %d is %c, expected %d", c, n->out_port[port].name,
                                 p - n->out_port[port].first, w->gz[net] ? '0' : w->go[net] ? '1' : 'x', e[p]);
                    }
                }
            }
        }
        /* the faults that can differ this cycle, 64 at a time */
        w->alen[w->cur ^ 1] = 0;
        int m = 0;
        for (int i = 0; i < nlive; i++) {
            int li = live[i];
            int net = w->fnet[li];
            int act = w->dcnt[li] > 0 || !(w->fsa[li] ? w->go[net] : w->gz[net]);
            if (!act)
                continue;
            w->lane_li[m++] = li;
            if (m == 64) {
                run_group(w, m, c);
                m = 0;
            }
        }
        if (m)
            run_group(w, m, c);
        w->fcycles += nlive;
        int k = 0;
        for (int i = 0; i < nlive; i++)
            if (!w->dead[live[i]])
                live[k++] = live[i];
        nlive = k;
        w->cur ^= 1;
        for (int f = 0; f < n->nffs; f++) {
            w->sz[f] = w->gz[n->ff[f].d];
            w->so[f] = w->go[n->ff[f].d];
        }
        if (w->tid == 0) {
            atomic_store(&sh->cycle0, c);
            if (sh->progress && sf_now_ms() - last > 1000) {
                last = sf_now_ms();
                fprintf(stderr, "\r%s: cycle %ld of %ld, %ld detected   ", sh->progress, c + 1, sh->cycles,
                        (long)atomic_load(&sh->detected));
            }
        }
    }
    free(live);
    return NULL;
}

void sf_fsim_result_free(sf_fsim_result *r)
{
    free(r->det);
    free(r->pot);
    free(r->split);
    memset(r, 0, sizeof *r);
}

/* The set's fields onto the netlist's ports: map[i] = first input (output) bit of
 * field i's port. */
static int map_fields(const sf_net *n, const sf_vec_set *vs, int out, int *map, sf_err *err)
{
    int nports = out ? n->nout_ports : n->nin_ports, used_bits = 0;
    for (int i = 0; i < vs->nfield[out]; i++) {
        const sf_vec_port *f = &vs->field[out][i];
        int p = out ? sf_net_out_port(n, f->name) : sf_net_in_port(n, f->name);
        if (p < 0)
            return sf_err_set(err, "%s: the set's %s field %s is no %s port of the netlist", n->top,
                              out ? "OUT" : "IN", f->name, out ? "output" : "input");
        const sf_port *P = out ? &n->out_port[p] : &n->in_port[p];
        if (P->width != f->width)
            return sf_err_set(err, "%s: port %s has %d bits, the set's field %d", n->top, f->name, P->width,
                              f->width);
        map[i] = P->first;
        used_bits += P->width;
    }
    if (used_bits != (out ? n->npo : n->npi)) {
        for (int p = 0; p < nports; p++) {
            const char *nm = out ? n->out_port[p].name : n->in_port[p].name;
            if (sf_vec_field(vs, out, nm) < 0)
                return sf_err_set(err, "%s: %s port %s has no field in the set", n->top, out ? "output" : "input", nm);
        }
    }
    return 0;
}

/* One pass over the set with the instances of sh (ninst of them) on T threads. */
static int run_pass(shared *sh, int ninst, int T, sf_err *err)
{
    const sf_net *n = sh->n;
    const sf_flist *fl = sh->fl;
    sf_fsim_result *r = sh->r;
    atomic_store(&sh->detected, 0);
    worker *ws = calloc((size_t)T, sizeof *ws);
    pthread_t *th = calloc((size_t)T, sizeof *th);
    int rc = 0;
    if (!ws || !th) {
        rc = sf_err_set(err, "fault simulation: out of memory");
        goto out;
    }
    size_t NN = (size_t)n->nnets, NG = (size_t)n->ngates + 1, NF = (size_t)n->nffs + 1, NP = (size_t)n->npo + 1;
    int *lvl_count = calloc((size_t)n->maxlevel + 2, sizeof *lvl_count);
    if (!lvl_count) {
        rc = sf_err_set(err, "fault simulation: out of memory");
        goto out;
    }
    for (int g = 0; g < n->ngates; g++)
        lvl_count[n->gate[g].level]++;
    for (int t = 0; t < T; t++) {
        worker *w = &ws[t];
        w->sh = sh;
        w->tid = t;
        w->faults = malloc(((size_t)ninst + 1) * sizeof(int));
        w->inst = malloc(((size_t)ninst + 1) * sizeof(int));
        if (!w->faults || !w->inst) {
            rc = sf_err_set(err, "fault simulation: out of memory");
            break;
        }
        /* blocks of 64 faults by turns: neighbours (similar cones) stay together */
        for (int i = 0; i < ninst; i++)
            if ((i / 64) % T == t) {
                w->inst[w->nf] = i;
                w->faults[w->nf++] = sh->ifault[i];
            }
        w->fnet = malloc(((size_t)w->nf + 1) * sizeof(int));
        w->fsa = malloc((size_t)w->nf + 1);
        w->dead = calloc((size_t)w->nf + 1, 1);
        w->doff = calloc((size_t)w->nf + 1, sizeof(int));
        w->dcnt = calloc((size_t)w->nf + 1, sizeof(int));
        w->gz = calloc(NN, 1);
        w->go = calloc(NN, 1);
        w->sz = calloc(NF, 1);
        w->so = calloc(NF, 1);
        w->fz = malloc(NN * 8);
        w->fo = malloc(NN * 8);
        w->nstamp = calloc(NN, sizeof(int));
        w->fstamp = calloc(NN, sizeof(int));
        w->fm0 = malloc(NN * 8);
        w->fm1 = malloc(NN * 8);
        w->seedstamp = calloc(NN, sizeof(int));
        w->seeds = malloc(NN * sizeof(int));
        w->dirty = malloc(NN * sizeof(int));
        w->gsched = calloc(NG, sizeof(int));
        w->pfstamp = calloc(NG, sizeof(int));
        w->pfslot = calloc(NG, sizeof(int));
        w->dstamp = calloc(NF, sizeof(int));
        w->ffdone = calloc(NF, sizeof(int));
        w->ffchk = malloc(2 * NF * sizeof(int));
        w->dm0 = malloc(NF * 8);
        w->dm1 = malloc(NF * 8);
        w->pstamp = calloc(NP, sizeof(int));
        w->pochk = malloc(NP * sizeof(int));
        w->pm0 = malloc(NP * 8);
        w->pm1 = malloc(NP * 8);
        w->bucket = calloc((size_t)n->maxlevel + 2, sizeof(int *));
        w->bcnt = calloc((size_t)n->maxlevel + 2, sizeof(int));
        int ok = w->faults && w->fnet && w->fsa && w->dead && w->doff && w->dcnt && w->gz && w->go && w->sz &&
                 w->so && w->fz && w->fo && w->nstamp && w->fstamp && w->fm0 && w->fm1 && w->seedstamp &&
                 w->seeds && w->dirty && w->gsched && w->pfstamp && w->pfslot && w->dstamp && w->ffdone &&
                 w->ffchk && w->dm0 && w->dm1 && w->pstamp && w->pochk && w->pm0 && w->pm1 &&
                 w->bucket && w->bcnt;
        for (int l = 1; ok && l <= n->maxlevel; l++)
            ok = (w->bucket[l] = malloc(((size_t)lvl_count[l] + 1) * sizeof(int))) != NULL;
        if (!ok) {
            rc = sf_err_set(err, "fault simulation: out of memory");
            break;
        }
        for (int i = 0; i < w->nf; i++) {
            w->fnet[i] = fl->f[w->faults[i]].net;
            w->fsa[i] = fl->f[w->faults[i]].sa;
        }
        /* the instances' power-up values: their flip-flop differences in cycle 0 */
        size_t ni = 0;
        for (int i = 0; i < w->nf; i++)
            ni += sh->icnt ? (size_t)sh->icnt[w->inst[i]] : 0;
        if (ni) {
            w->arena[0] = malloc(ni * sizeof(uint32_t));
            w->acap[0] = ni;
            if (!w->arena[0]) {
                rc = sf_err_set(err, "fault simulation: out of memory");
                break;
            }
            for (int i = 0; i < w->nf; i++) {
                int ii = w->inst[i];
                w->doff[i] = (int)w->alen[0];
                w->dcnt[i] = sh->icnt[ii];
                memcpy(w->arena[0] + w->alen[0], sh->iarena + sh->ioff[ii], (size_t)sh->icnt[ii] * sizeof(uint32_t));
                w->alen[0] += (size_t)sh->icnt[ii];
            }
        }
        /* constants; undriven nets and the flip-flops start X (z = o = 0) */
        w->gz[SF_NET_C0] = 1;
        w->go[SF_NET_C1] = 1;
    }
    free(lvl_count);
    if (rc)
        goto out;
    int started = 0;
    for (int t = 1; t < T; t++) {
        if (pthread_create(&th[t], NULL, work, &ws[t]))
            break;
        started = t;
    }
    work(&ws[0]);
    for (int t = 1; t <= started; t++)
        pthread_join(th[t], NULL);
    if (sh->progress)
        fprintf(stderr, "\r%*s\r", 70, "");
    for (int t = 0; t < T; t++) {
        if (ws[t].oom && !rc)
            rc = sf_err_set(err, "fault simulation: out of memory");
        if (started + 1 < T && t > started && ws[t].nf && !rc)
            rc = sf_err_set(err, "fault simulation: could not start thread %d", t);
        r->gate_evals += ws[t].evals;
        r->fault_cycles += ws[t].fcycles;
    }
    if (!sh->icnt) { /* pass 1 */
        r->good_bits = ws[0].good_bits;
        r->good_mismatch = ws[0].good_mismatch;
        memcpy(r->first_mismatch, ws[0].first_mismatch, sizeof r->first_mismatch);
    }
out:
    for (int t = 0; ws && t < T; t++) {
        worker *w = &ws[t];
        free(w->faults), free(w->inst), free(w->fnet), free(w->fsa), free(w->dead), free(w->doff), free(w->dcnt);
        free(w->gz), free(w->go), free(w->sz), free(w->so), free(w->fz), free(w->fo), free(w->nstamp);
        free(w->fstamp), free(w->fm0), free(w->fm1), free(w->seedstamp), free(w->seeds), free(w->dirty);
        free(w->gsched), free(w->pfstamp), free(w->pfslot), free(w->dstamp), free(w->ffdone), free(w->ffchk);
        free(w->dm0), free(w->dm1), free(w->pstamp), free(w->pochk), free(w->pm0), free(w->pm1);
        for (int l = 0; w->bucket && l <= n->maxlevel; l++)
            free(w->bucket[l]);
        free(w->bucket), free(w->bcnt);
        free(w->arena[0]), free(w->arena[1]);
        for (int k = 0; k < 64; k++)
            free(w->lbuf[k]);
    }
    free(ws);
    free(th);
    return rc;
}

/* Pass 2, the power-up case split: a fault that was not detected but reached a compared
 * output as X, whose site's cone ends at SPLIT_MAX flip-flops or fewer, is simulated once
 * for every assignment of those flip-flops' power-up values (every other flip-flop X).
 * Detected in each case, it is detected whatever the chip powers up in: a stuck enable
 * that leaves a memory bit holding its power-up value is caught by two reads that expect
 * different values, which no single three-valued run can show. */
#define SPLIT_MAX 2
static int split_pass(shared *sh, const int *which, int nwhich, int T, sf_err *err)
{
    const sf_net *n = sh->n;
    const sf_flist *fl = sh->fl;
    sf_fsim_result *r = sh->r;
    int cap = 1024, ninst = 0, rc = 0;
    int *ifault = malloc((size_t)cap * sizeof *ifault), *ioff = malloc((size_t)cap * sizeof *ioff);
    int *icnt = malloc((size_t)cap * sizeof *icnt);
    uint32_t *iarena = malloc((size_t)cap * SPLIT_MAX * sizeof *iarena);
    int *queue = malloc((size_t)n->nnets * sizeof *queue), *seen = calloc((size_t)n->nnets, sizeof *seen);
    if (!ifault || !ioff || !icnt || !iarena || !queue || !seen) {
        rc = sf_err_set(err, "fault simulation: out of memory");
        goto out;
    }
    int stamp = 0;
    for (int i = 0; i < nwhich; i++) {
        int f = which[i];
        if (r->det[f] >= 0 || !r->pot[f])
            continue;
        const sf_fault *F = &fl->f[f];
        int ffs[SPLIT_MAX + 1], nff = 0, qn = 0;
        stamp++;
        if (F->kind == SF_F_STEM) {
            queue[qn++] = F->net;
        } else {
            sf_reader rd = n->rd[F->rd];
            if (rd.kind == SF_RD_GATE)
                queue[qn++] = n->gate[rd.idx].out;
            else if (rd.kind == SF_RD_FF)
                ffs[nff++] = rd.idx;
            else
                continue;
        }
        for (int q = 0; q < qn && nff <= SPLIT_MAX && q < 256; q++) {
            int net = queue[q];
            for (int j = n->rd_start[net]; j < n->rd_start[net + 1] && nff <= SPLIT_MAX; j++) {
                sf_reader rd = n->rd[j];
                if (rd.kind == SF_RD_FF) {
                    int dup = 0;
                    for (int k = 0; k < nff; k++)
                        dup |= ffs[k] == rd.idx;
                    if (!dup)
                        ffs[nff++] = rd.idx;
                } else if (rd.kind == SF_RD_GATE) {
                    int o = n->gate[rd.idx].out;
                    if (seen[o] != stamp) {
                        seen[o] = stamp;
                        queue[qn++] = o;
                    }
                }
            }
        }
        if (nff == 0 || nff > SPLIT_MAX)
            continue;
        for (int a = 0; a < (1 << nff); a++) {
            if (ninst == cap) {
                cap *= 2;
                int *p1 = realloc(ifault, (size_t)cap * sizeof *ifault), *p2 = realloc(ioff, (size_t)cap * sizeof *ioff);
                int *p3 = realloc(icnt, (size_t)cap * sizeof *icnt);
                uint32_t *p4 = realloc(iarena, (size_t)cap * SPLIT_MAX * sizeof *iarena);
                if (p1)
                    ifault = p1;
                if (p2)
                    ioff = p2;
                if (p3)
                    icnt = p3;
                if (p4)
                    iarena = p4;
                if (!p1 || !p2 || !p3 || !p4) {
                    rc = sf_err_set(err, "fault simulation: out of memory");
                    goto out;
                }
            }
            ifault[ninst] = f;
            ioff[ninst] = ninst * SPLIT_MAX;
            icnt[ninst] = nff;
            for (int k = 0; k < nff; k++)
                iarena[ninst * SPLIT_MAX + k] = (uint32_t)ffs[k] << 2 | ((a >> k & 1) ? 1u : 2u);
            ninst++;
        }
    }
    if (!ninst)
        goto out;
    long *idet = malloc((size_t)ninst * sizeof *idet);
    unsigned char *ipot = calloc((size_t)ninst, 1);
    if (!idet || !ipot) {
        free(idet);
        free(ipot);
        rc = sf_err_set(err, "fault simulation: out of memory");
        goto out;
    }
    for (int i = 0; i < ninst; i++)
        idet[i] = -1;
    sh->ifault = ifault;
    sh->ioff = ioff;
    sh->icnt = icnt;
    sh->iarena = iarena;
    sh->idet = idet;
    sh->ipot = ipot;
    rc = run_pass(sh, ninst, T, err);
    /* a fault is detected when each of its cases is, by the last case's cycle */
    for (int i = 0; !rc && i < ninst;) {
        int f = ifault[i], j = i;
        long last = 0;
        int all = 1;
        while (j < ninst && ifault[j] == f) {
            all &= idet[j] >= 0;
            if (idet[j] > last)
                last = idet[j];
            j++;
        }
        if (all) {
            r->det[f] = last;
            r->split[f] = 1;
            r->split_detected++;
        }
        i = j;
    }
    free(idet);
    free(ipot);
out:
    sh->ioff = sh->icnt = NULL;
    sh->iarena = NULL;
    free(ifault);
    free(ioff);
    free(icnt);
    free(iarena);
    free(queue);
    free(seen);
    return rc;
}

int sf_fsim_run(const sf_net *n, const sf_flist *fl, const int *which, int nwhich, const sf_vec_set *vs,
                const sf_fsim_opts *o, sf_fsim_result *r, sf_err *err)
{
    memset(r, 0, sizeof *r);
    double t0 = sf_now_ms();
    int T = o && o->threads > 0 ? o->threads : 1;
    int imap[256], omap[256];
    if (vs->nfield[0] > 256 || vs->nfield[1] > 256)
        return sf_err_set(err, "vector set: too many fields");
    if (map_fields(n, vs, 0, imap, err) || map_fields(n, vs, 1, omap, err))
        return -1;
    shared sh;
    memset(&sh, 0, sizeof sh);
    sh.n = n;
    sh.fl = fl;
    sh.r = r;
    sh.cycles = vs->info.cycles;
    sh.progress = o ? o->progress : NULL;
    r->cycles = sh.cycles;
    r->det = malloc(((size_t)fl->n + 1) * sizeof *r->det);
    r->pot = calloc((size_t)fl->n + 1, 1);
    r->split = calloc((size_t)fl->n + 1, 1);
    sh.pi = malloc((size_t)sh.cycles * (size_t)n->npi + 1);
    sh.exp = malloc((size_t)sh.cycles * (size_t)n->npo + 1);
    if (!r->det || !r->pot || !r->split || !sh.pi || !sh.exp) {
        free(sh.pi);
        free(sh.exp);
        sf_fsim_result_free(r);
        return sf_err_set(err, "fault simulation: out of memory");
    }
    for (int i = 0; i < fl->n; i++)
        r->det[i] = -1;
    sf_vec_val val[256];
    for (long c = 0; c < sh.cycles; c++)
        for (int out = 0; out < 2; out++) {
            sf_vec_get(vs, out, c, val);
            for (int i = 0; i < vs->nfield[out]; i++)
                for (int b = 0; b < vs->field[out][i].width; b++) {
                    int x = val[i].xd >> (b / 4) & 1, bit = (int)(val[i].v[b / 64] >> (b % 64) & 1);
                    if (out)
                        sh.exp[c * n->npo + omap[i] + b] = (int8_t)(x ? -1 : bit);
                    else
                        sh.pi[c * n->npi + imap[i] + b] = (uint8_t)(x ? 2 : bit);
                }
        }
    sh.ifault = which;
    sh.idet = r->det;
    sh.ipot = r->pot;
    int rc = 0;
    /* pass 1: the faults as they are; the result arrays are indexed by instance, so
     * map back */
    {
        long *idet = malloc(((size_t)nwhich + 1) * sizeof *idet);
        unsigned char *ipot = calloc((size_t)nwhich + 1, 1);
        if (!idet || !ipot) {
            free(idet);
            free(ipot);
            rc = sf_err_set(err, "fault simulation: out of memory");
            goto out;
        }
        for (int i = 0; i < nwhich; i++)
            idet[i] = -1;
        sh.idet = idet;
        sh.ipot = ipot;
        rc = run_pass(&sh, nwhich, T, err);
        for (int i = 0; !rc && i < nwhich; i++) {
            r->det[which[i]] = idet[i];
            r->pot[which[i]] = ipot[i];
        }
        free(idet);
        free(ipot);
    }
    if (!rc && o && o->split)
        rc = split_pass(&sh, which, nwhich, T, err);
out:
    free(sh.pi);
    free(sh.exp);
    r->seconds = (sf_now_ms() - t0) / 1000.0;
    if (rc)
        sf_fsim_result_free(r);
    return rc;
}
