/* mpi_composite.c — the hardware's compositing tree spread over MPI ranks
 * (sf_mpi.h, docs/mpi.md).
 *
 * Fixed-point compositing is not associative, so the ranks do not invent their own
 * reduction order (no MPI_Reduce, no binary swap): every chip of the k-d tree is
 * evaluated once, by one rank, from exactly the two child frames the RTL chip
 * would see, with sf_chip_pixel. What is distributed is only WHERE each chip runs.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "sf_mpi.h"

double sf_mpi_thread_cpu_ms(void)
{
    struct timespec t;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return (double)t.tv_sec * 1e3 + (double)t.tv_nsec * 1e-6;
}

double sf_mpi_process_cpu_ms(void)
{
    struct timespec t;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return (double)t.tv_sec * 1e3 + (double)t.tv_nsec * 1e-6;
}

/* Where each node's frame is produced: a leaf on its block's owner, a chip on the
 * rank of its low child (a rank owning a whole subtree composites it without
 * sending anything; a chip joining two ranks costs one frame transfer). */
static void node_ranks(const sf_kd *kd, const int *owner, int *where)
{
    for (int i = kd->nnodes - 1; i >= 0; i--) { /* children have larger indices (preorder) */
        const sf_kd_node *n = &kd->node[i];
        where[i] = n->leaf ? owner[n->block] : where[n->low];
    }
}

/* The chip on every pixel: out = chip(a = low, b = high, front bit). */
static void chip_frame(const sf_frame *a, const sf_frame *b, int b_front, sf_mode mode, sf_chip_cfg cfg,
                       sf_frame *out, int *sat)
{
    size_t n = sf_frame_pixels(out);
    for (size_t p = 0; p < n; p++)
        sf_chip_pixel(a->px + p * SF_LANES, b->px + p * SF_LANES, b_front, mode, cfg, out->px + p * SF_LANES, sat);
}

/* A stream of len bytes from rank `from` (tag = node index) decoded into *f. */
static int recv_frame(MPI_Comm comm, unsigned char *buf, size_t len, int from, int node, const char *name,
                      sf_frame *f, sf_mpi_comp_stats *st, sf_err *err)
{
    MPI_Recv(buf, (int)len, MPI_BYTE, from, node, comm, MPI_STATUS_IGNORE);
    double c0 = sf_mpi_thread_cpu_ms();
    if (sf_stream_decode(name, buf, len, f, err))
        return -1;
    st->codec_cpu_ms += sf_mpi_thread_cpu_ms() - c0;
    st->bytes_recv += (long long)len;
    st->frames_recv++;
    return 0;
}

/* f encoded into a new buffer (*buf, freed by the caller after the wait) and sent to
 * rank dest with tag node, without waiting. */
static int send_frame(MPI_Comm comm, const sf_frame *f, size_t len, int dest, int node, unsigned char **buf,
                      MPI_Request *req, sf_mpi_comp_stats *st, sf_err *err)
{
    *buf = malloc(len);
    if (!*buf)
        return sf_err_set(err, "mpi composite: out of memory");
    double c0 = sf_mpi_thread_cpu_ms();
    if (sf_stream_encode(f, *buf, len, err))
        return -1;
    st->codec_cpu_ms += sf_mpi_thread_cpu_ms() - c0;
    MPI_Isend(*buf, (int)len, MPI_BYTE, dest, node, comm, req);
    st->bytes_sent += (long long)len;
    st->frames_sent++;
    return 0;
}

/* What the nodes of one composite share on this rank. */
typedef struct comp {
    MPI_Comm comm;
    int me, width, height;
    sf_mode mode;
    sf_chip_cfg cfg;
    const int *where;     /* node -> the rank that produces its frame */
    sf_frame *made;       /* chip results made here */
    sf_frame *got;        /* frames received from other ranks */
    const sf_frame **val; /* node -> its frame on this rank */
    unsigned char *rbuf;  /* the receive buffer, len bytes: one stream */
    size_t len;
    sf_mpi_comp_stats *st;
    sf_err *err;
} comp;

/* Node i, a chip of this rank: its two children's frames (made here or received)
 * through the chip with front bit bf, into made[i]. */
static int chip_node(const comp *c, const sf_kd_node *n, int i, int bf, int *any_sat)
{
    const sf_frame *in[2];
    int kids[2] = {n->low, n->high};
    for (int k = 0; k < 2; k++) {
        int kid = kids[k], from = c->where[kid];
        if (from == c->me) {
            in[k] = c->val[kid];
            continue;
        }
        /* tag = node index: unique within the frame's composite */
        char name[64];
        snprintf(name, sizeof name, "rank %d node %d", from, kid);
        if (recv_frame(c->comm, c->rbuf, c->len, from, kid, name, &c->got[kid], c->st, c->err))
            return -1;
        in[k] = &c->got[kid];
    }
    if (sf_frame_init(&c->made[i], c->width, c->height, c->cfg.w, c->mode, c->err))
        return -1;
    c->made[i].block = -1;
    double c0 = sf_mpi_thread_cpu_ms();
    chip_frame(in[0], in[1], bf, c->mode, c->cfg, &c->made[i], any_sat);
    c->st->chip_cpu_ms += sf_mpi_thread_cpu_ms() - c0;
    c->st->chips++;
    c->val[i] = &c->made[i];
    return 0;
}

/* On the root rank: the root node's frame (made here or received) copied into *root. */
static int root_frame(const comp *c, sf_frame *root)
{
    const sf_frame *r = NULL;
    if (c->where[0] == c->me) {
        r = c->val[0];
    } else {
        if (recv_frame(c->comm, c->rbuf, c->len, c->where[0], 0, "root", &c->got[0], c->st, c->err))
            return -1;
        r = &c->got[0];
    }
    if (sf_frame_init(root, c->width, c->height, c->cfg.w, c->mode, c->err))
        return -1;
    memcpy(root->px, r->px, sf_frame_pixels(root) * SF_LANES * sizeof *root->px);
    root->block = -1;
    return 0;
}

/* The size of every stream of a width x height frame (header + lanes of W bits),
 * which must fit one MPI message. */
static int stream_len(int width, int height, sf_mode mode, sf_chip_cfg cfg, size_t *len, sf_err *err)
{
    sf_frame tmpl = {0};
    if (sf_frame_init(&tmpl, width, height, cfg.w, mode, err)) {
        sf_frame_free(&tmpl);
        return -1;
    }
    *len = sf_stream_size(&tmpl);
    sf_frame_free(&tmpl);
    if (*len > (size_t)0x7fffffff)
        return sf_err_set(err, "mpi composite: a %dx%d semiframe stream exceeds one MPI message", width, height);
    return 0;
}

int sf_mpi_composite(MPI_Comm comm, const sf_kd *kd, const int *owner, const sf_frame *frames,
                     const unsigned char *front, sf_mode mode, sf_chip_cfg cfg, int width, int height,
                     int root_rank, int flip_chip, sf_frame *root, int *sat, sf_mpi_comp_stats *st, sf_err *err)
{
    comp c = {.comm = comm, .width = width, .height = height, .mode = mode, .cfg = cfg, .st = st, .err = err};
    MPI_Comm_rank(comm, &c.me);
    int me = c.me;
    memset(st, 0, sizeof *st);
    memset(root, 0, sizeof *root);
    int nn = kd->nnodes, rc = -1, any_sat = 0;
    int *where = calloc((size_t)nn, sizeof *where);
    c.where = where;
    c.made = calloc((size_t)nn, sizeof *c.made);
    c.got = calloc((size_t)nn, sizeof *c.got);
    c.val = calloc((size_t)nn, sizeof *c.val);
    unsigned char **sbuf = calloc((size_t)nn, sizeof *sbuf);
    MPI_Request *req = calloc((size_t)nn + 1, sizeof *req);
    int nreq = 0;
    if (!where || !c.made || !c.got || !c.val || !sbuf || !req) {
        sf_err_set(err, "mpi composite: out of memory");
        goto done;
    }
    node_ranks(kd, owner, where);
    if (stream_len(width, height, mode, cfg, &c.len, err))
        goto done;
    c.rbuf = malloc(c.len);
    if (!c.rbuf) {
        sf_err_set(err, "mpi composite: out of memory");
        goto done;
    }

    for (int i = nn - 1; i >= 0; i--) {
        const sf_kd_node *n = &kd->node[i];
        if (where[i] != me)
            continue;
        if (n->leaf)
            c.val[i] = &frames[n->block];
        else if (chip_node(&c, n, i, front[n->chip] ^ (n->chip == flip_chip), &any_sat))
            goto done;
        /* the parent lives elsewhere (or this is the root and root_rank is elsewhere): send */
        int dest = n->parent >= 0 ? where[n->parent] : root_rank;
        if (dest != me) {
            if (send_frame(comm, c.val[i], c.len, dest, i, &sbuf[i], &req[nreq], st, err))
                goto done;
            nreq++;
        }
    }
    if (me == root_rank && root_frame(&c, root))
        goto done;
    /* the saturation flags of every chip end on the root rank, like the RTL's ORed stat_sat */
    MPI_Reduce(&any_sat, sat, 1, MPI_INT, MPI_LOR, root_rank, comm);
    rc = 0;
done:
    if (nreq)
        MPI_Waitall(nreq, req, MPI_STATUSES_IGNORE);
    if (c.made && c.got && sbuf)
        for (int i = 0; i < nn; i++) {
            sf_frame_free(&c.made[i]);
            sf_frame_free(&c.got[i]);
            free(sbuf[i]);
        }
    free(c.rbuf);
    free(where);
    free(c.made);
    free(c.got);
    free(c.val);
    free(sbuf);
    free(req);
    return rc;
}

int sf_mpi_gather_leaves(MPI_Comm comm, const sf_kd *kd, const int *owner, const sf_frame *frames, sf_mode mode,
                         sf_chip_cfg cfg, int width, int height, int root_rank, sf_frame *all, long long *bytes,
                         sf_err *err)
{
    int me;
    MPI_Comm_rank(comm, &me);
    *bytes = 0;
    sf_frame tmpl = {0};
    if (sf_frame_init(&tmpl, width, height, cfg.w, mode, err))
        return -1;
    size_t len = sf_stream_size(&tmpl);
    sf_frame_free(&tmpl);
    unsigned char *buf = malloc(len);
    if (!buf)
        return sf_err_set(err, "mpi gather: out of memory");
    int rc = 0;
    /* leaf order on every rank; blocking sends are safe: root_rank receives in the same order */
    for (int i = 0; i < kd->nleaves && !rc; i++) {
        int b = kd->node[kd->leaf_node[i]].block, src = owner[b];
        if (me == root_rank && src == me) {
            rc = sf_frame_init(&all[b], width, height, cfg.w, mode, err);
            if (!rc) {
                memcpy(all[b].px, frames[b].px, sf_frame_pixels(&all[b]) * SF_LANES * sizeof *all[b].px);
                all[b].block = b;
            }
        } else if (me == root_rank) {
            MPI_Recv(buf, (int)len, MPI_BYTE, src, 1000000 + b, comm, MPI_STATUS_IGNORE);
            char name[64];
            snprintf(name, sizeof name, "rank %d block %d", src, b);
            rc = sf_stream_decode(name, buf, len, &all[b], err);
        } else if (src == me) {
            rc = sf_stream_encode(&frames[b], buf, len, err);
            if (!rc) {
                MPI_Send(buf, (int)len, MPI_BYTE, root_rank, 1000000 + b, comm);
                *bytes += (long long)len;
            }
        }
    }
    free(buf);
    return rc;
}
