/* sf_mpi_main.c — `semiframe mpi`: the renderer and the chip tree over MPI ranks
 * (docs/mpi.md).
 *
 * Each rank owns some blocks of the scene's k-d grid, reads only their voxels plus
 * ghost layers from the volume file, keeps them for the whole run, and for every
 * frame (a view or transfer function broadcast by rank 0) renders its blocks'
 * semiframes; the semiframes are then composited over the hardware's tree
 * (mpi_composite.c) so rank 0's root stream and image are bit-identical to
 * `semiframe render` on one process. Only semiframes move between ranks.
 */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "sf_file.h"
#include "sf_mpi.h"
#include "sf_opt.h"
#include "sf_outputs.h"
#include "sf_render.h"
#include "sf_scene.h"
#include "sf_pipeline.h"
#include "sf_metrics.h"
#include "sf_synth.h"
#include "sf_tree.h"

#define MAX_FRAMES 4096

typedef struct args {
    const char *scene, *out, *assign, *fault;
    sf_opt_list sets, frame_files;
    int use_default, orbit, no_cull, write_leaves, check, progress;
} args;

static args cli;

static int check_fault(void *dst, const char *v, sf_err *err)
{
    if (strcmp(v, "order") && strcmp(v, "ghost") && strcmp(v, "reload"))
        return sf_err_set(err, "'%s': not one of order, ghost, reload", v);
    *(const char **)dst = v;
    return 0;
}

static const sf_opt opts[] = {
    {"default", 0, SF_OPT_FLAG, &cli.use_default, NULL,
     "the built-in scene (its synthetic volume is written once by rank 0 to\nDIR/volume.nrrd, then read per rank like "
     "any file)", 0, 0, NULL},
    {"set", 0, SF_OPT_LIST, &cli.sets, "S.K=V", "override a scene key in every frame, e.g. --set image.width=64", 0, 0,
     NULL},
    {"orbit", 0, SF_OPT_INT, &cli.orbit, "K", "K frames, the eye turned by 360/K degrees of azimuth each time", 1,
     SF_OPT_LIST_MAX, NULL},
    {"frame", 0, SF_OPT_LIST, &cli.frame_files, "S.ini",
     "one more frame from another scene file (same volume and block grid; view,\ntransfer function, image, render "
     "and chip keys may differ)", 0, 0, NULL},
    {"assign", 0, SF_OPT_STR, &cli.assign, "SPEC",
     "block -> rank: contiguous (even leaf-order runs, default), subtree (whole\nsubtrees per rank, P-1 transfers), "
     "roundrobin, or one rank per block id,\ne.g. 0,0,1,2,2", 0, 0, NULL},
    {"no-cull", 0, SF_OPT_FLAG, &cli.no_cull, NULL, "composite every block, empty or not", 0, 0, NULL},
    {"check", 0, SF_OPT_FLAG, &cli.check, NULL,
     "also gather every leaf on rank 0, run the C model tree over them\n(sf_tree_composite) and require its root == "
     "the distributed root", 0, 0, NULL},
    {"write-leaves", 0, SF_OPT_FLAG, &cli.write_leaves, NULL,
     "each rank writes its blocks' semiframes (DIR/frame_NNNN/semiframes/)", 0, 0, NULL},
    {"out", 'o', SF_OPT_STR, &cli.out, "DIR", "output directory (default sim/out/<scene name>-mpi)", 0, 0, NULL},
    {"fault", 0, SF_OPT_CALL, &cli.fault, "KIND",
     "for tests: 'order' flips the root chip's front bit, 'ghost' reads one voxel\nmore than the ghosts need on "
     "every side, 'reload' reads the voxels again\nfor every frame", 0, 0, check_fault},
    {"progress", 0, SF_OPT_FLAG, &cli.progress, NULL, "progress line on stderr even when it is not a terminal", 0, 0,
     NULL},
    {0},
};

static const sf_cmd cmd = {
    "mpi", "SCENE.ini | --default [options]   (under mpirun -n P)",
    "Render a scene on P MPI ranks: each rank reads only its blocks' voxels (plus ghost\n"
    "layers), renders their semiframes, and the ranks composite them over the chip tree\n"
    "(the same tree, operator and order as the hardware), so rank 0's root stream and\n"
    "image equal `semiframe render`'s bit for bit.\n",
    opts, 0, 1,
    "Writes DIR/frame_NNNN/root.sfs, render.png and tree.txt per frame and DIR/mpi_report.tsv\n"
    "(one row per frame and rank: blocks, bytes read and expected, render and composite ms,\n"
    "bytes sent).\n", NULL};

/* Every rank parses the same argv; only rank 0 speaks. 0 = go on, else the exit code + 1. */
static int parse_args(int argc, char **argv, int rank)
{
    const char *args_[argc > 0 ? argc : 1];
    int nargs, rc;
    if (rank) { /* the other ranks stay quiet: their messages would repeat rank 0's */
        FILE *null = fopen("/dev/null", "w");
        FILE *so = stdout, *se = stderr;
        if (null)
            stdout = stderr = null;
        rc = sf_opt_parse(&cmd, argc, argv, args_, &nargs);
        stdout = so, stderr = se;
        if (null)
            fclose(null);
    } else {
        rc = sf_opt_parse(&cmd, argc, argv, args_, &nargs);
    }
    if (rc)
        return sf_opt_exit(rc) + 1;
    cli.scene = nargs ? args_[0] : NULL;
    if (!!cli.scene == cli.use_default)
        return (rank ? SF_EXIT_USAGE : sf_opt_usage_error(&cmd, "give one scene file or --default (--help)")) + 1;
    if (cli.orbit + cli.frame_files.n > MAX_FRAMES)
        return (rank ? SF_EXIT_USAGE : sf_opt_usage_error(&cmd, "more than %d frames", MAX_FRAMES)) + 1;
    return 0;
}

/* 1 on every rank when any rank failed; the failing ranks print their message. */
static int any_failed(int failed, int rank, const sf_err *err)
{
    int any = 0;
    failed = failed != 0; /* fallible calls return -1: MAX over ranks needs a positive flag */
    if (failed) {
        if (rank)
            fprintf(stderr, "%s %s: rank %d: %s\n", sf_opt_program, cmd.name, rank, err->msg);
        else
            sf_opt_fail(&cmd, err);
    }
    MPI_Allreduce(&failed, &any, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
    return any;
}

/* Fields a frame may not change: they decide which voxels each rank holds. */
static int same_file(const char *a, const char *b)
{
    if (!strcmp(a, b))
        return 1;
    /* the same file named by two scene files in different folders */
    char *ra = realpath(a, NULL), *rb = realpath(b, NULL);
    int same = ra && rb && !strcmp(ra, rb);
    free(ra);
    free(rb);
    return same;
}

static int same_volume(const sf_scene *a, const sf_scene *b)
{
    return same_file(a->file, b->file) && a->synth == b->synth && !memcmp(a->size, b->size, sizeof a->size) &&
           a->raw == b->raw && !memcmp(a->raw_dims, b->raw_dims, sizeof a->raw_dims) && a->raw_type == b->raw_type &&
           a->raw_big_endian == b->raw_big_endian && !memcmp(a->spacing, b->spacing, sizeof a->spacing) &&
           !memcmp(a->grid, b->grid, sizeof a->grid);
}

/* Rank 0: the frames of the run (view/transfer function per frame). */
static int build_frames(sf_scene **frames_out, int *nframes, sf_err *err)
{
    sf_scene base;
    if (sf_scene_open(cli.scene, cli.sets.v, cli.sets.n, &base, err))
        return -1;
    int n = (cli.orbit ? cli.orbit : 1) + cli.frame_files.n;
    sf_scene *f = calloc((size_t)n, sizeof *f);
    if (!f)
        return sf_err_set(err, "mpi: out of memory");
    int k = 0;
    for (int i = 0; i < (cli.orbit ? cli.orbit : 1); i++) {
        f[k] = base;
        if (cli.orbit) {
            char set[128];
            snprintf(set, sizeof set, "camera.azimuth=%.17g", base.azimuth + 360.0 * i / cli.orbit);
            if (sf_scene_override(&f[k], set, err)) {
                free(f);
                return -1;
            }
        }
        k++;
    }
    for (int i = 0; i < cli.frame_files.n; i++, k++) {
        if (sf_scene_open(cli.frame_files.v[i], cli.sets.v, cli.sets.n, &f[k], err)) {
            free(f);
            return -1;
        }
        if (!same_volume(&base, &f[k])) {
            free(f);
            return sf_err_set(err, "%s: changes the volume or the block grid; a frame may change only the view, "
                              "transfer function, image, render and chip keys", cli.frame_files.v[i]);
        }
    }
    *frames_out = f;
    *nframes = n;
    return 0;
}

/* Rank 0, synthetic scenes: generate the volume once and write it as NRRD, so the
 * ranks read boxes of a file like for any other scene. */
static int stage_synthetic(sf_scene *frames, int n, const char *out, sf_err *err)
{
    const sf_scene *s = &frames[0];
    sf_synth syn;
    if (sf_synth_parse(sf_scene_synth_name(s->synth), &syn, err))
        return -1;
    sf_volume v;
    if (sf_synth_make(&syn, s->size, &v, err))
        return -1;
    char path[4096];
    snprintf(path, sizeof path, "%.4000s/volume.nrrd", out);
    int rc = sf_volume_write_nrrd(path, &v, 0, err);
    sf_volume_free(&v);
    if (rc)
        return -1;
    for (int i = 0; i < n; i++) {
        frames[i].synth = SF_SCENE_SYNTH_NONE;
        snprintf(frames[i].file, sizeof frames[i].file, "%s", path);
    }
    return 0;
}

/* Per-rank figures of one frame, gathered on rank 0 for the report. */
enum { ST_BLOCKS, ST_RENDERED, ST_READS, ST_BYTES_READ, ST_BYTES_EXPECTED, ST_RESIDENT, ST_RENDER_MS, ST_COMP_MS,
       ST_SENT, ST_RECV, ST_FRAMES_SENT, ST_CHIPS, ST_RENDER_CPU, ST_CHIP_CPU, ST_CODEC_CPU, ST_N };

typedef struct rank_state {
    int rank, nranks;
    sf_volume_info info;
    sf_kd full;
    int *owner;            /* block -> rank */
    sf_mpi_block *blk;     /* nblocks; only owned ones are used */
    sf_frame *q;           /* nblocks quantized semiframes (owned, kept ones this frame) */
    unsigned char *empty, *keep, *front;
    long long total_read, total_expected;
} rank_state;

static int ghost_of(const sf_volume_info *info, const sf_tf *tf, const sf_render_opts *o, int below[3], int above[3],
                    sf_err *err)
{
    /* The renderer says how many ghost layers these options need; ask it over a
     * one-voxel stand-in volume (no voxels are read for that). */
    float one = 0.0f;
    sf_volume dummy;
    memset(&dummy, 0, sizeof dummy);
    dummy.dims[0] = dummy.dims[1] = dummy.dims[2] = 1;
    memcpy(dummy.spacing, info->spacing, sizeof dummy.spacing);
    dummy.data = &one;
    snprintf(dummy.name, sizeof dummy.name, "%.200s", info->data_path);
    sf_renderer *r;
    if (sf_renderer_new(&dummy, tf, o, &r, err))
        return -1;
    sf_render_ghost(r, below, above);
    sf_renderer_free(r);
    return 0;
}

/* Rank 0: a frame's root stream, image and tree.txt (the leaves' RTL run, mpi/mpi_rtl.sh,
 * reads it). */
static int write_frame_outputs(const char *dir, const sf_scene *sc, const rank_state *rs, const sf_kd *kd,
                               const sf_camera *cam, const sf_frame *root, sf_err *err)
{
    char path[4400];
    snprintf(path, sizeof path, "%.4000s/root.sfs", dir);
    if (sf_out_stream(path, root, err))
        return -1;
    snprintf(path, sizeof path, "%.4000s/render.png", dir);
    if (sf_out_display(path, root, sc->background, sc->round, NULL, err))
        return -1;
    sf_tree_desc t = {.sc = sc, .nblocks = rs->full.nblocks, .keep = rs->keep, .mode = sc->mode};
    if (sf_pipeline_front_inputs(cam, rs->info.spacing, kd, rs->front, sc->source, &t, err))
        return -1;
    return sf_out_tree_txt(dir, cmd.name, &t, err);
}

/* One frame on every rank. Returns 0, or -1 with err set on a failing rank (the
 * caller agrees on failure collectively). st receives this rank's figures. */
static int render_frame(rank_state *rs, const args *a, const sf_scene *sc, const char *fdir, double st[ST_N],
                        sf_renderer **rd, sf_err *err)
{
    int nb = rs->full.nblocks;
    sf_tf tf;
    sf_camera cam;
    sf_render_opts o;
    if (sf_pipeline_setup(sc, rs->info.dims, rs->info.spacing, &tf, &cam, &o, err))
        return -1;
    memcpy(o.volume_dims, rs->info.dims, sizeof o.volume_dims);
    int below[3], above[3];
    if (ghost_of(&rs->info, &tf, &o, below, above, err))
        return -1;
    int extra = a->fault && !strcmp(a->fault, "ghost");
    double t0 = MPI_Wtime(), c0 = sf_mpi_process_cpu_ms();
    for (int b = 0; b < nb; b++) {
        if (rs->owner[b] != rs->rank)
            continue;
        st[ST_BLOCKS]++;
        int did = 0;
        if (a->fault && !strcmp(a->fault, "reload"))
            sf_mpi_block_free(&rs->blk[b]);
        if (sf_mpi_block_load(&rs->info, sc->grid, b, below, above, extra, &rs->blk[b], &did, err))
            return -1;
        if (did) {
            /* expected: the block box plus exactly the renderer's ghosts, clipped (with
             * --fault ghost the read box is wider and the two must differ) */
            long long exp = 1;
            for (int i = 0; i < 3; i++) {
                int lo = rs->blk[b].lo[i] - below[i], hi = rs->blk[b].hi[i] + above[i];
                lo = lo < 0 ? 0 : lo;
                hi = hi > rs->info.dims[i] ? rs->info.dims[i] : hi;
                exp *= hi - lo;
            }
            exp *= (long long)sf_voxel_size(rs->info.type);
            st[ST_READS]++;
            st[ST_BYTES_READ] += (double)rs->blk[b].bytes_read;
            st[ST_BYTES_EXPECTED] += (double)exp;
        }
        st[ST_RESIDENT] += (double)rs->blk[b].vol.dims[0] * rs->blk[b].vol.dims[1] * rs->blk[b].vol.dims[2] *
                           (double)sf_voxel_size(rs->info.type);
        if (sf_renderer_new(&rs->blk[b].vol, &tf, &o, &rd[b], err))
            return -1;
        int e = sf_render_block_is_empty(rd[b], b);
        if (e < 0)
            return sf_err_set(err, "%s: block %d: emptiness test failed", sc->source, b);
        rs->empty[b] = (unsigned char)e;
    }
    /* every rank learns every block's emptiness (nblocks bytes), so all build the same culled tree */
    MPI_Allreduce(MPI_IN_PLACE, rs->empty, nb, MPI_UNSIGNED_CHAR, MPI_MAX, MPI_COMM_WORLD);
    sf_kd_keep_mask(nb, rs->empty, !a->no_cull, rs->keep);
    sf_mode mode = sc->mode;
    for (int b = 0; b < nb; b++) {
        if (rs->owner[b] != rs->rank)
            continue;
        sf_frame_free(&rs->q[b]);
        sf_fframe ff = {0};
        if (rs->keep[b]) {
            st[ST_RENDERED]++;
            if (sf_render_block(rd[b], &cam, b, &ff, err))
                return -1;
        } else {
            /* culled: the identity frame it would render to (only written with --write-leaves) */
            if (sf_fframe_init(&ff, sc->width, sc->height, mode, err))
                return -1;
            ff.block = b;
            sf_kd_block_box(sc->grid, rs->info.dims, b, ff.lo, ff.hi);
        }
        int rc = sf_fframe_quantize(&ff, sc->w, &rs->q[b], err);
        sf_fframe_free(&ff);
        if (rc)
            return -1;
        if (a->write_leaves) {
            char path[4400];
            snprintf(path, sizeof path, "%s/semiframes/block_%04d.sfs", fdir, b);
            if (sf_stream_write(path, &rs->q[b], err))
                return -1;
        }
    }
    st[ST_RENDER_MS] = (MPI_Wtime() - t0) * 1e3;
    st[ST_RENDER_CPU] = sf_mpi_process_cpu_ms() - c0;
    return 0;
}

/* Rank 0: the frames, the output directory, the volume header; then everyone gets
 * them. */
static int setup_run(rank_state *rs, sf_scene **frames, int *nframes, char *out, size_t outlen, sf_scene *sc,
                     sf_err *err)
{
    int fail = 0;
    if (!rs->rank) {
        fail = build_frames(frames, nframes, err);
        if (!fail) {
            if (cli.out)
                snprintf(out, outlen, "%s", cli.out);
            else
                snprintf(out, outlen, "sim/out/%s-mpi", (*frames)[0].name);
            fail = sf_mkdir_p(out, err);
        }
        if (!fail && (*frames)[0].synth != SF_SCENE_SYNTH_NONE)
            fail = stage_synthetic(*frames, *nframes, out, err);
        if (!fail)
            fail = sf_pipeline_probe(&(*frames)[0], &rs->info, err);
        if (!fail && rs->info.encoding != SF_ENC_RAW)
            fprintf(stderr, "semiframe mpi: %s: %s data cannot be seeked: every rank reads the whole data region\n",
                    rs->info.data_path, rs->info.encoding == SF_ENC_GZIP ? "gzip" : "ascii");
    }
    if (any_failed(fail, rs->rank, err))
        return -1;
    MPI_Bcast(nframes, 1, MPI_INT, 0, MPI_COMM_WORLD);
    MPI_Bcast(&rs->info, (int)sizeof rs->info, MPI_BYTE, 0, MPI_COMM_WORLD);
    MPI_Bcast(out, (int)outlen, MPI_CHAR, 0, MPI_COMM_WORLD);
    if (!rs->rank)
        *sc = (*frames)[0];
    MPI_Bcast(sc, (int)sizeof *sc, MPI_BYTE, 0, MPI_COMM_WORLD);
    return 0;
}

/* Every rank: the full tree, the block -> rank map, the per-block state. The tree and
 * the map are computed alike on every rank: they fail alike, and only rank 0 says so. */
static int setup_ranks(rank_state *rs, const sf_scene *sc, sf_renderer ***rd, sf_err *err)
{
    int fail = sf_kd_build(&rs->full, sc->grid, NULL, err);
    int nb = fail ? 0 : rs->full.nblocks;
    if (!fail) {
        rs->owner = calloc((size_t)nb, sizeof *rs->owner);
        rs->blk = calloc((size_t)nb, sizeof *rs->blk);
        rs->q = calloc((size_t)nb, sizeof *rs->q);
        rs->empty = calloc((size_t)nb, 1);
        rs->keep = calloc((size_t)nb, 1);
        rs->front = calloc((size_t)nb, 1);
        *rd = calloc((size_t)nb, sizeof **rd);
        if (!rs->owner || !rs->blk || !rs->q || !rs->empty || !rs->keep || !rs->front || !*rd)
            fail = sf_err_set(err, "mpi: out of memory");
    }
    if (!fail)
        fail = sf_mpi_assign(cli.assign, &rs->full, rs->nranks, rs->owner, err);
    if (fail && !rs->rank)
        sf_opt_fail(&cmd, err);
    return fail ? -1 : 0;
}

/* Rank 0: the report's header row and the map of blocks to ranks. */
static int open_report(const rank_state *rs, const sf_scene *sc, const char *out, int nframes, FILE **tsv,
                       sf_err *err)
{
    char path[4200];
    snprintf(path, sizeof path, "%.4000s/mpi_report.tsv", out);
    *tsv = fopen(path, "w");
    if (!*tsv)
        return sf_err_set(err, "%s: cannot create: %s", path, strerror(errno));
    fprintf(*tsv, "frame\tranks\trank\tblocks\trendered\treads\tbytes_read\tbytes_expected\tbytes_resident"
                  "\tdata_bytes\trender_ms\tcomposite_ms\tbytes_sent\tbytes_recv\tframes_sent\tchips"
                  "\tcontrol_bytes\trender_cpu_ms\tchip_cpu_ms\tcodec_cpu_ms\n");
    printf("mpi %s: %d ranks, grid %dx%dx%d, %d frames; blocks per rank:", sc->name, rs->nranks, sc->grid[0],
           sc->grid[1], sc->grid[2], nframes);
    for (int r = 0; r < rs->nranks; r++) {
        printf(" %d:", r);
        int first = 1;
        for (int b = 0; b < rs->full.nblocks; b++)
            if (rs->owner[b] == r) {
                printf("%s%d", first ? "" : ",", b);
                first = 0;
            }
        if (first)
            printf("-");
    }
    printf("\n");
    return 0;
}

/* --check: the distributed schedule against the one-process C model of the tree.
 * Collective; returns 1 on rank 0 when they differ. */
static int check_frame(const rank_state *rs, const sf_kd *kd, const sf_scene *sc, const sf_frame *root, int k)
{
    int nb = rs->full.nblocks, bad = 0;
    sf_chip_cfg cfg = {sc->w, sc->round};
    sf_err err = {{0}};
    sf_frame *all = calloc((size_t)nb, sizeof *all);
    const sf_frame **leaves = calloc((size_t)kd->nleaves, sizeof *leaves);
    long long gb = 0;
    if (!all || !leaves || sf_mpi_gather_leaves(MPI_COMM_WORLD, kd, rs->owner, rs->q, sc->mode, cfg, sc->width,
                                                sc->height, 0, all, &gb, &err)) {
        fprintf(stderr, "rank %d: %s\n", rs->rank, all && leaves ? err.msg : "mpi: out of memory");
        MPI_Abort(MPI_COMM_WORLD, 1);
    }
    if (!rs->rank) {
        for (int i = 0; i < kd->nleaves; i++)
            leaves[i] = &all[kd->node[kd->leaf_node[i]].block];
        sf_frame ref = {0};
        int rsat = 0;
        if (sf_tree_composite(kd, leaves, rs->front, sc->mode, cfg, &ref, NULL, &rsat, &err)) {
            fprintf(stderr, "%s\n", err.msg);
            MPI_Abort(MPI_COMM_WORLD, 1);
        }
        bad = memcmp(ref.px, root->px, sf_frame_pixels(&ref) * SF_LANES * sizeof *ref.px) != 0;
        printf("check frame %d: distributed root %s the C model tree over the gathered leaves\n", k,
               bad ? "DIFFERS FROM" : "==");
        sf_frame_free(&ref);
    }
    for (int b = 0; b < nb; b++)
        sf_frame_free(&all[b]);
    free(all);
    free(leaves);
    return bad;
}

/* Rank 0: one frame's rows of the report and its summary line. */
static void report_frame(FILE *tsv, const rank_state *rs, const sf_scene *sc, const sf_kd *kd, const double *all,
                         int k, long long control, int sat)
{
    long long data_bytes =
        (long long)rs->info.dims[0] * rs->info.dims[1] * rs->info.dims[2] * (long long)sf_voxel_size(rs->info.type);
    double rmax = 0, cmax = 0, moved = 0, nmoved = 0;
    for (int r = 0; r < rs->nranks && all; r++) {
        const double *s = all + (size_t)r * ST_N;
        rmax = s[ST_RENDER_MS] > rmax ? s[ST_RENDER_MS] : rmax;
        cmax = s[ST_COMP_MS] > cmax ? s[ST_COMP_MS] : cmax;
        moved += s[ST_SENT];
        nmoved += s[ST_FRAMES_SENT];
        fprintf(tsv, "%d\t%d\t%d\t%.0f\t%.0f\t%.0f\t%.0f\t%.0f\t%.0f\t%lld\t%.3f\t%.3f\t%.0f\t%.0f\t%.0f\t%.0f\t%lld\t%.3f\t%.3f\t%.3f\n",
                k, rs->nranks, r, s[ST_BLOCKS], s[ST_RENDERED], s[ST_READS], s[ST_BYTES_READ], s[ST_BYTES_EXPECTED],
                s[ST_RESIDENT], data_bytes, s[ST_RENDER_MS], s[ST_COMP_MS], s[ST_SENT], s[ST_RECV],
                s[ST_FRAMES_SENT], s[ST_CHIPS], control, s[ST_RENDER_CPU], s[ST_CHIP_CPU], s[ST_CODEC_CPU]);
        if (s[ST_READS] > 0)
            printf("  frame %d rank %d: read %.0f bytes of %lld for %.0f blocks + ghosts (expected %.0f: %s)\n", k,
                   r, s[ST_BYTES_READ], data_bytes, s[ST_BLOCKS], s[ST_BYTES_EXPECTED],
                   s[ST_BYTES_READ] == s[ST_BYTES_EXPECTED] ? "equal" : "DIFFERENT");
    }
    fflush(tsv);
    printf("frame %d: azimuth %g, %d of %d blocks modelled, render %.1f ms (slowest rank), composite %.1f ms, "
           "moved %.0f semiframes = %.0f bytes%s\n",
           k, sc->azimuth, kd->nleaves, rs->full.nblocks, rmax, cmax, nmoved, moved,
           sat ? " (a colour add SATURATED)" : "");
}

/* One frame on every rank: render, composite over the tree, check, report. */
static int run_frame(rank_state *rs, const sf_scene *sc, const char *out, int k, int nframes, FILE *tsv,
                     sf_renderer **rd, sf_err *err)
{
    int nb = rs->full.nblocks, fail = 0;
    long long control = (long long)sizeof *sc + nb; /* scene + emptiness allreduce */
    char fdir[4200];
    snprintf(fdir, sizeof fdir, "%.4000s/frame_%04d", out, k);
    if (!rs->rank) {
        char sdir[4300];
        snprintf(sdir, sizeof sdir, "%s/semiframes", fdir);
        fail = sf_mkdir_p(cli.write_leaves ? sdir : fdir, err);
    }
    if (any_failed(fail, rs->rank, err))
        return -1;
    double st[ST_N] = {0};
    fail = render_frame(rs, &cli, sc, fdir, st, rd, err);
    for (int b = 0; b < nb; b++) {
        sf_renderer_free(rd[b]);
        rd[b] = NULL;
    }
    if (any_failed(fail, rs->rank, err))
        return -1;
    /* every rank builds the same culled tree and front bits from the broadcast state */
    sf_kd kd;
    if (sf_kd_build(&kd, sc->grid, cli.no_cull ? NULL : rs->keep, err)) {
        fprintf(stderr, "%s\n", err->msg);
        MPI_Abort(MPI_COMM_WORLD, 1);
    }
    sf_tf tf;
    sf_camera cam;
    sf_render_opts o;
    sf_pipeline_setup(sc, rs->info.dims, rs->info.spacing, &tf, &cam, &o, err);
    sf_camera_kd_fronts(&cam, &kd, rs->info.dims, rs->info.spacing, rs->front);
    sf_chip_cfg cfg = {sc->w, sc->round};
    int flip = cli.fault && !strcmp(cli.fault, "order") && kd.nchips > 0 ? 0 : -1;
    MPI_Barrier(MPI_COMM_WORLD); /* the composite's time starts when every render is done */
    double t0 = MPI_Wtime();
    sf_frame root = {0};
    int sat = 0;
    sf_mpi_comp_stats cs;
    if (sf_mpi_composite(MPI_COMM_WORLD, &kd, rs->owner, rs->q, rs->front, sc->mode, cfg, sc->width, sc->height, 0,
                         flip, &root, &sat, &cs, err)) {
        fprintf(stderr, "rank %d: %s\n", rs->rank, err->msg);
        MPI_Abort(MPI_COMM_WORLD, 1);
    }
    st[ST_COMP_MS] = (MPI_Wtime() - t0) * 1e3;
    st[ST_SENT] = (double)cs.bytes_sent;
    st[ST_RECV] = (double)cs.bytes_recv;
    st[ST_FRAMES_SENT] = cs.frames_sent;
    st[ST_CHIPS] = cs.chips;
    st[ST_CHIP_CPU] = cs.chip_cpu_ms;
    st[ST_CODEC_CPU] = cs.codec_cpu_ms;
    int check_bad = cli.check ? check_frame(rs, &kd, sc, &root, k) : 0;
    rs->total_read += (long long)st[ST_BYTES_READ];
    rs->total_expected += (long long)st[ST_BYTES_EXPECTED];
    double *all = rs->rank ? NULL : calloc((size_t)rs->nranks * ST_N, sizeof *all);
    MPI_Gather(st, ST_N, MPI_DOUBLE, all, ST_N, MPI_DOUBLE, 0, MPI_COMM_WORLD);
    if (!rs->rank) {
        fail = write_frame_outputs(fdir, sc, rs, &kd, &cam, &root, err);
        if (!fail && check_bad)
            fail = sf_err_set(err, "frame %d: --check: the distributed root differs from the C model tree", k);
        report_frame(tsv, rs, sc, &kd, all, k, control, sat);
        if (cli.progress)
            fprintf(stderr, "\rmpi: frame %d/%d%s", k + 1, nframes, k + 1 == nframes ? "\n" : "");
        free(all);
    }
    sf_frame_free(&root);
    sf_kd_free(&kd);
    return any_failed(fail, rs->rank, err) ? -1 : 0;
}

static void free_ranks(rank_state *rs)
{
    for (int b = 0; b < rs->full.nblocks && rs->blk; b++) {
        sf_mpi_block_free(&rs->blk[b]);
        if (rs->q)
            sf_frame_free(&rs->q[b]);
    }
    free(rs->owner);
    free(rs->blk);
    free(rs->q);
    free(rs->empty);
    free(rs->keep);
    free(rs->front);
    sf_kd_free(&rs->full);
}

int main(int argc, char **argv)
{
    MPI_Init(&argc, &argv);
    rank_state rs;
    memset(&rs, 0, sizeof rs);
    MPI_Comm_rank(MPI_COMM_WORLD, &rs.rank);
    MPI_Comm_size(MPI_COMM_WORLD, &rs.nranks);
    int rc = parse_args(argc, argv, rs.rank);
    if (rc) {
        MPI_Finalize();
        return rc - 1;
    }
    cli.progress = cli.progress || isatty(2);
    sf_err err = {{0}};
    sf_scene *frames = NULL, sc;
    int nframes = 0;
    char out[4096] = "";
    FILE *tsv = NULL;
    sf_renderer **rd = NULL;
    rc = SF_EXIT_FAIL;
    if (setup_run(&rs, &frames, &nframes, out, sizeof out, &sc, &err) || setup_ranks(&rs, &sc, &rd, &err))
        goto finish;
    int fail = !rs.rank && open_report(&rs, &sc, out, nframes, &tsv, &err);
    if (any_failed(fail, rs.rank, &err))
        goto finish;
    for (int k = 0; k < nframes; k++) {
        /* the frame's view and transfer function: the only thing broadcast */
        if (!rs.rank)
            sc = frames[k];
        MPI_Bcast(&sc, (int)sizeof sc, MPI_BYTE, 0, MPI_COMM_WORLD);
        if (run_frame(&rs, &sc, out, k, nframes, tsv, rd, &err))
            goto finish;
    }
    rc = SF_EXIT_OK;
finish:
    if (tsv)
        fclose(tsv);
    free(rd);
    free_ranks(&rs);
    free(frames);
    MPI_Finalize();
    return rc;
}
