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

int sf_mpi_composite(MPI_Comm comm, const sf_kd *kd, const int *owner, const sf_frame *frames,
                     const unsigned char *front, sf_mode mode, sf_chip_cfg cfg, int width, int height,
                     int root_rank, int flip_chip, sf_frame *root, int *sat, sf_mpi_comp_stats *st, sf_err *err)
{
    int me;
    MPI_Comm_rank(comm, &me);
    memset(st, 0, sizeof *st);
    memset(root, 0, sizeof *root);
    int nn = kd->nnodes, rc = -1, any_sat = 0;
    int *where = calloc((size_t)nn, sizeof *where);
    sf_frame *made = calloc((size_t)nn, sizeof *made);      /* chip results made here */
    sf_frame *got = calloc((size_t)nn, sizeof *got);        /* frames received from other ranks */
    const sf_frame **val = calloc((size_t)nn, sizeof *val); /* node -> its frame on this rank */
    unsigned char **sbuf = calloc((size_t)nn, sizeof *sbuf);
    MPI_Request *req = calloc((size_t)nn + 1, sizeof *req);
    unsigned char *rbuf = NULL;
    int nreq = 0;
    sf_frame tmpl = {0};
    if (!where || !made || !got || !val || !sbuf || !req) {
        sf_err_set(err, "mpi composite: out of memory");
        goto done;
    }
    node_ranks(kd, owner, where);
    /* every stream of this frame has the same size: header + lanes of W bits */
    if (sf_frame_init(&tmpl, width, height, cfg.w, mode, err))
        goto done;
    size_t len = sf_stream_size(&tmpl);
    if (len > (size_t)0x7fffffff) {
        sf_err_set(err, "mpi composite: a %dx%d semiframe stream exceeds one MPI message", width, height);
        goto done;
    }
    rbuf = malloc(len);
    if (!rbuf) {
        sf_err_set(err, "mpi composite: out of memory");
        goto done;
    }

    for (int i = nn - 1; i >= 0; i--) {
        const sf_kd_node *n = &kd->node[i];
        if (where[i] != me)
            continue;
        if (n->leaf) {
            val[i] = &frames[n->block];
        } else {
            const sf_frame *in[2];
            int kids[2] = {n->low, n->high};
            for (int k = 0; k < 2; k++) {
                int c = kids[k];
                if (where[c] == me) {
                    in[k] = val[c];
                    continue;
                }
                /* tag = node index: unique within the frame's composite */
                char name[64];
                snprintf(name, sizeof name, "rank %d node %d", where[c], c);
                if (recv_frame(comm, rbuf, len, where[c], c, name, &got[c], st, err))
                    goto done;
                in[k] = &got[c];
            }
            if (sf_frame_init(&made[i], width, height, cfg.w, mode, err))
                goto done;
            made[i].block = -1;
            int bf = front[n->chip] ^ (n->chip == flip_chip);
            double c0 = sf_mpi_thread_cpu_ms();
            chip_frame(in[0], in[1], bf, mode, cfg, &made[i], &any_sat);
            st->chip_cpu_ms += sf_mpi_thread_cpu_ms() - c0;
            st->chips++;
            val[i] = &made[i];
        }
        /* the parent lives elsewhere (or this is the root and root_rank is elsewhere): send */
        int dest = n->parent >= 0 ? where[n->parent] : root_rank;
        if (dest != me) {
            if (send_frame(comm, val[i], len, dest, i, &sbuf[i], &req[nreq], st, err))
                goto done;
            nreq++;
        }
    }
    if (me == root_rank) {
        const sf_frame *r = NULL;
        if (where[0] == me) {
            r = val[0];
        } else {
            if (recv_frame(comm, rbuf, len, where[0], 0, "root", &got[0], st, err))
                goto done;
            r = &got[0];
        }
        if (sf_frame_init(root, width, height, cfg.w, mode, err))
            goto done;
        memcpy(root->px, r->px, sf_frame_pixels(root) * SF_LANES * sizeof *root->px);
        root->block = -1;
    }
    /* the saturation flags of every chip end on the root rank, like the RTL's ORed stat_sat */
    MPI_Reduce(&any_sat, sat, 1, MPI_INT, MPI_LOR, root_rank, comm);
    rc = 0;
done:
    if (nreq)
        MPI_Waitall(nreq, req, MPI_STATUSES_IGNORE);
    if (made && got && sbuf)
        for (int i = 0; i < nn; i++) {
            sf_frame_free(&made[i]);
            sf_frame_free(&got[i]);
            free(sbuf[i]);
        }
    sf_frame_free(&tmpl);
    free(rbuf);
    free(where);
    free(made);
    free(got);
    free(val);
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
