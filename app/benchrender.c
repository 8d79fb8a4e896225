/* benchrender.c — `semiframe benchrender`: how fast the ray caster is
 * (`make bench-render`, results in docs/renderer.md).
 *
 * Renders 256^3 synthetic volumes (Marschner-Lobb, concentric shells) and the CT
 * head (64x64x93 as stored, and resampled trilinearly to about 256^2 x 176 at
 * isotropic spacing) into 512x512 with the default options, one block, and
 * reports the median ms per frame of a few repeats, lattice points and classified
 * samples per second, and the same with early termination and/or empty-space
 * skipping switched off. The first frame (which also copies the block out of the
 * volume and computes its gradients) is reported separately, in CPU time. A PNG of each default frame goes to --out.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "sf_file.h"
#include "sf_opt.h"
#include "sf_png.h"
#include "sf_render.h"
#include "sf_resample.h"
#include "sf_synth.h"
#include "sf_volume.h"

static struct {
    const char *data, *outdir, *only, *config;
    int size, image, repeats, threads, brick, progress;
} bo = {"data", "build/bench", NULL, NULL, 256, 512, 3, 1, 0, 0};

static const sf_opt opts[] = {
    {"data", 0, SF_OPT_STR, &bo.data, "DIR", "sample volumes (headsq.nrrd); default data (the shipped ones)", 0, 0, NULL},
    {"size", 0, SF_OPT_INT, &bo.size, "N", "synthetic volume edge (256)", 2, 1024, NULL},
    {"image", 0, SF_OPT_INT, &bo.image, "N", "image edge in pixels (512)", 1, 8192, NULL},
    {"repeats", 0, SF_OPT_INT, &bo.repeats, "R", "frames timed per configuration, median reported (3)", 1, 100, NULL},
    {"threads", 0, SF_OPT_INT, &bo.threads, "T", "worker threads (1: the per-core figure)", 0, 1024, NULL},
    {"brick", 0, SF_OPT_INT, &bo.brick, "B", "empty-space brick edge in voxels (the default, 8)", 1, 1024, NULL},
    {"out", 'o', SF_OPT_STR, &bo.outdir, "DIR", "write a PNG of each default frame there (build/bench)", 0, 0, NULL},
    {"progress", 0, SF_OPT_FLAG, &bo.progress, NULL, "progress line on stderr (default: when it is a terminal)", 0, 0,
     NULL},
    {"only", 0, SF_OPT_STR, &bo.only, "NAME", "run one volume: ml, shells, ct, ct256", 0, 0, NULL},
    {"config", 0, SF_OPT_STR, &bo.config, "NAME",
     "run one configuration: default, no-early-termination, no-empty-skip,\nbrute-force", 0, 0, NULL},
    {0},
};

static const sf_cmd cmd = {"benchrender", "[options]",
                           "Benchmark the ray caster: 256^3 synthetic volumes and the CT head into 512x512.\n", opts,
                           0, 0, NULL, NULL};

static double now_ms(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return 1e3 * (double)t.tv_sec + 1e-6 * (double)t.tv_nsec;
}

/* CPU time of the whole process: with other jobs on the machine the wall clock
 * measures the machine's load as much as the renderer. */
static double cpu_ms(void)
{
    struct timespec t;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return 1e3 * (double)t.tv_sec + 1e-6 * (double)t.tv_nsec;
}

static int cmp_d(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

typedef struct bench_vol {
    const char *name, *what;
    sf_volume v;
    sf_tf tf;
    double dir[3], up[3];
} bench_vol;

static void write_png(const char *dir, const char *name, const sf_fframe *f)
{
    char path[4200];
    snprintf(path, sizeof path, "%s/%s.png", dir, name);
    uint8_t *rgb = malloc((size_t)f->width * f->height * 3);
    if (!rgb)
        return;
    for (int i = 0; i < f->width * f->height; i++)
        for (int c = 0; c < 3; c++) { /* over a black background: the colour is Cgen */
            double x = f->px[(size_t)i * 4 + c];
            rgb[(size_t)i * 3 + c] = (uint8_t)(x <= 0 ? 0 : x >= 1 ? 255 : (int)(x * 255.0 + 0.5));
        }
    sf_err err;
    if (sf_png_write_rgb8(path, f->width, f->height, rgb, &err))
        fprintf(stderr, "benchrender: %s\n", err.msg);
    free(rgb);
}

/* Time one configuration: the first frame and the median of `repeats` more. */
static int run(bench_vol *bv, const sf_render_opts *o, const char *label, int repeats, const char *outdir)
{
    sf_err err;
    sf_renderer *r;
    if (sf_renderer_new(&bv->v, &bv->tf, o, &r, &err)) {
        fprintf(stderr, "benchrender: %s\n", err.msg);
        return -1;
    }
    sf_camera cam;
    sf_camera_fit(bv->v.dims, bv->v.spacing, bv->dir, bv->up, 0, &cam);
    sf_fframe f;
    double t0 = cpu_ms();
    if (sf_render_block(r, &cam, 0, &f, &err)) {
        fprintf(stderr, "benchrender: %s\n", err.msg);
        sf_renderer_free(r);
        return -1;
    }
    double first = cpu_ms() - t0; /* CPU time, like cpu_ms: includes the block copy */
    if (outdir && strcmp(label, "default") == 0)
        write_png(outdir, bv->name, &f);
    sf_fframe_free(&f);
    double *ms = calloc((size_t)repeats, sizeof *ms), *cms = calloc((size_t)repeats, sizeof *cms);
    sf_render_stats st;
    for (int i = 0; i < repeats; i++) {
        t0 = now_ms();
        double c0 = cpu_ms();
        sf_render_block(r, &cam, 0, &f, &err);
        ms[i] = now_ms() - t0;
        cms[i] = cpu_ms() - c0;
        sf_fframe_free(&f);
    }
    sf_renderer_stats(r, &st);
    qsort(ms, (size_t)repeats, sizeof *ms, cmp_d);
    qsort(cms, (size_t)repeats, sizeof *cms, cmp_d);
    double med = ms[repeats / 2], cmed = cms[repeats / 2];
    /* Rates per CPU second (the machine is shared; wall time is printed too). */
    printf("%-8s %-22s %9.1f %9.1f %9.1f %8.2f %8.2f %6.1f%% %7.1f%%\n", bv->name, label, first, med, cmed,
           (double)st.samples / (cmed * 1e3), (double)st.classified / (cmed * 1e3),
           st.samples ? 100.0 * (double)st.skipped / (double)st.samples : 0.0,
           st.rays ? 100.0 * (double)st.terminated / (double)st.rays : 0.0);
    fflush(stdout);
    free(ms);
    free(cms);
    sf_renderer_free(r);
    return 0;
}

static void tf_ct(sf_tf *tf)
{
    /* The CT head scene's transfer function (scenes/ct_head.ini): skin faint, bone dense. */
    memset(tf, 0, sizeof *tf);
    sf_tf_add_color(tf, 0, 0, 0, 0, NULL);
    sf_tf_add_color(tf, 600, 0.9, 0.55, 0.45, NULL);
    sf_tf_add_color(tf, 1200, 1.0, 0.85, 0.75, NULL);
    sf_tf_add_color(tf, 1800, 1.0, 1.0, 0.95, NULL);
    sf_tf_add_alpha(tf, 0, 0, NULL);
    sf_tf_add_alpha(tf, 550, 0, NULL);
    sf_tf_add_alpha(tf, 800, 0.04, NULL);
    sf_tf_add_alpha(tf, 1300, 0.05, NULL);
    sf_tf_add_alpha(tf, 1600, 0.6, NULL);
    sf_tf_add_alpha(tf, 3926, 0.9, NULL);
}

int main(int argc, char **argv)
{
    bo.progress = isatty(2);
    const char *args[argc > 0 ? argc : 1];
    int nargs, prc = sf_opt_parse(&cmd, argc, argv, args, &nargs);
    if (prc)
        return sf_opt_exit(prc);
    const char *data = bo.data, *outdir = bo.outdir, *only = bo.only, *config = bo.config;
    int size = bo.size, image = bo.image, repeats = bo.repeats, threads = bo.threads, brick = bo.brick,
        progress = bo.progress;
    sf_err merr;
    if (sf_mkdir_p(outdir, &merr))
        outdir = NULL;

    bench_vol vols[4];
    int nv = 0;
    sf_err err;
    int dims[3] = {size, size, size};
    static const double view[3] = {0.6, -0.7, 0.4};
    const char *names[4] = {"ml", "shells", "ct", "ct256"};
    for (int k = 0; k < 4; k++) {
        if (only && strcmp(only, names[k]))
            continue;
        bench_vol *b = &vols[nv];
        memset(b, 0, sizeof *b);
        b->name = names[k];
        memcpy(b->dir, view, sizeof b->dir);
        b->up[2] = 1.0;
        if (k < 2) {
            sf_synth s;
            sf_synth_defaults(&s, k == 0 ? SF_SYNTH_ML : SF_SYNTH_SHELLS);
            if (sf_synth_make(&s, dims, &b->v, &err)) {
                fprintf(stderr, "benchrender: %s\n", err.msg);
                return 1;
            }
            memset(&b->tf, 0, sizeof b->tf);
            if (k == 0) { /* ML: the default scene's f = 0.5 shell, thicker */
                b->what = "Marschner-Lobb, f=0.5 layer";
                sf_tf_add_color(&b->tf, 0.0, 0.2, 0.4, 1.0, NULL);
                sf_tf_add_color(&b->tf, 0.5, 1.0, 0.85, 0.45, NULL);
                sf_tf_add_color(&b->tf, 1.0, 1.0, 0.2, 0.1, NULL);
                sf_tf_add_alpha(&b->tf, 0.0, 0.0, NULL);
                sf_tf_add_alpha(&b->tf, 0.40, 0.0, NULL);
                sf_tf_add_alpha(&b->tf, 0.50, 0.5, NULL);
                sf_tf_add_alpha(&b->tf, 0.60, 0.0, NULL);
                sf_tf_add_alpha(&b->tf, 1.0, 0.0, NULL);
            } else { /* shells: the outer parts of each shell */
                b->what = "4 concentric shells";
                sf_tf_add_color(&b->tf, 0.0, 0.3, 0.5, 1.0, NULL);
                sf_tf_add_color(&b->tf, 1.0, 1.0, 0.6, 0.3, NULL);
                sf_tf_add_alpha(&b->tf, 0.0, 0.0, NULL);
                sf_tf_add_alpha(&b->tf, 0.6, 0.0, NULL);
                sf_tf_add_alpha(&b->tf, 1.0, 0.08, NULL);
            }
        } else {
            char path[4200];
            snprintf(path, sizeof path, "%s/headsq.nrrd", data);
            sf_volume ct;
            if (sf_volume_load(path, &ct, &err)) {
                fprintf(stderr, "benchrender: %s\n", err.msg);
                return 1;
            }
            tf_ct(&b->tf);
            /* Slice 1 is the crown (VTK shows headsq with view-up -z): face-on, from
             * slightly above. */
            b->dir[0] = 0.3;
            b->dir[1] = -1.0;
            b->dir[2] = -0.15;
            b->up[2] = -1.0;
            if (k == 2) {
                b->v = ct;
                b->what = "CT head 64x64x93 (3.2,3.2,1.5)";
            } else {
                if (sf_volume_resample_iso(&ct, size, &b->v, &err)) {
                    fprintf(stderr, "benchrender: %s\n", err.msg);
                    return 1;
                }
                sf_volume_free(&ct);
                b->what = "CT head resampled";
            }
        }
        nv++;
    }
    long ncpu = sysconf(_SC_NPROCESSORS_ONLN);
    printf("# semiframe benchrender: %dx%d image, %d repeat(s), %d thread(s) (%ld CPUs online)\n", image, image,
           repeats, threads, ncpu);
    for (int k = 0; k < nv; k++)
        printf("# %-7s %s: %dx%dx%d voxels, spacing %g %g %g\n", vols[k].name, vols[k].what, vols[k].v.dims[0],
               vols[k].v.dims[1], vols[k].v.dims[2], vols[k].v.spacing[0], vols[k].v.spacing[1], vols[k].v.spacing[2]);
    printf("%-8s %-22s %9s %9s %9s %8s %8s %7s %8s\n", "volume", "config", "first_cpu", "wall_ms", "cpu_ms", "Mpts/s",
           "Msmp/s", "skip", "ET_rays");
    for (int k = 0; k < nv; k++) {
        for (int c = 0; c < 4; c++) {
            sf_render_opts o;
            sf_render_opts_default(&o);
            o.width = o.height = image;
            o.threads = threads;
            o.progress = progress;
            if (brick)
                o.brick = brick;
            const char *label = "default";
            if (c == 1) {
                o.et_threshold = 0.0;
                label = "no-early-termination";
            } else if (c == 2) {
                o.empty_skip = 0;
                label = "no-empty-skip";
            } else if (c == 3) {
                o.et_threshold = 0.0;
                o.empty_skip = 0;
                label = "brute-force";
            }
            if (config && strcmp(config, label))
                continue;
            if (run(&vols[k], &o, label, repeats, outdir))
                return 1;
        }
        sf_volume_free(&vols[k].v);
    }
    return 0;
}
