/* sf_peer.c — semiframe's side of the peer comparison (`make bench-peers`,
 * docs/renderer.md "Against VTK and VolPack"), through the renderer's C API only.
 *
 *   sf_peer prep --data DIR --out DIR [--size N] [--volume PATH]...
 *       Write the workload's volumes as 8-bit raw files that every peer reads
 *       (NAME.raw, x fastest; NAME.txt: "dims X Y Z" and "spacing SX SY SZ") and the
 *       frames' cameras (NAME.cam: one parallel camera a line, "eye target up
 *       view_height", 1 degree apart about the up axis).
 *   sf_peer render --case DIR/NAME --shade 0|1 --threads T [--frames F]
 *                  [--save DIR --save-frames LIST] [--precision double|single]
 *       Render the F frames (after one untimed warm-up frame) and print
 *       "ms_per_frame X" (wall) and "cpu_ms_per_frame X" (all threads), the medians
 *       of the frames' times (frame_times.h); save chosen frames as 8-bit PPM (display over black),
 *       with --raw 1 also the float semiframe (frameNNN.f64, RGBA doubles).
 *   sf_peer truth --case DIR/NAME --shade 0|1 --frame I --out FILE
 *       The ground truth of one frame: one block, double precision, step 1/8
 *       voxel, no early termination, 65536-entry tables; RGB doubles.
 *   sf_peer psnr TRUTH IMAGE.ppm
 *       PSNR (peak 1, over R, G, B) of an 8-bit image against a truth file.
 *
 * The workload (the same in bench/peers/vtk_peer.py and volpack_peer.c): 512x512,
 * grey ramp colour 0 -> 0, 255 -> 1, opacity 0:0 40:0 80:0.1 255:0.5 per voxel,
 * step one voxel (the smallest spacing), trilinear, parallel projection, early
 * termination at T < 0.008, Blinn-Phong ka 0.3 kd 0.7 ks 0.2 n 20 with a headlight
 * when shaded.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "frame_times.h"
#include "peer_cameras.h"
#include "sf_render.h"
#include "sf_resample.h"
#include "sf_synth.h"
#include "sf_volume.h"

#define IMG 512
#define GT_DIV 8
#define GT_LUT 65536

static void usage(FILE *f)
{
    fprintf(f, "usage: sf_peer prep --data DIR --out DIR [--size N] [--volume PATH]...\n"
               "       sf_peer render --case DIR/NAME --shade 0|1 --threads T [--frames F] [--save DIR "
               "--save-frames 0,10] [--raw 1] [--precision double|single]\n"
               "       sf_peer truth --case DIR/NAME --shade 0|1 --frame I --out FILE\n"
               "       sf_peer psnr TRUTH IMAGE.ppm\n");
}

static int fail(const char *msg)
{
    fprintf(stderr, "sf_peer: %s\n", msg);
    return 1;
}

static double clock_ms(clockid_t id)
{
    struct timespec t;
    clock_gettime(id, &t);
    return 1e3 * (double)t.tv_sec + 1e-6 * (double)t.tv_nsec;
}
static double now_ms(void) { return clock_ms(CLOCK_MONOTONIC); }
/* CPU time of the whole process, every thread: on a shared machine it shows what
 * the frames cost apart from the waits for a core. */
static double cpu_ms(void) { return clock_ms(CLOCK_PROCESS_CPUTIME_ID); }

/* ------------------------------------------------------------------ the workload */

static void workload_tf(sf_tf *tf)
{
    memset(tf, 0, sizeof *tf);
    sf_tf_add_color(tf, 0.0, 0.0, 0.0, 0.0, NULL);
    sf_tf_add_color(tf, 255.0, 1.0, 1.0, 1.0, NULL);
    sf_tf_add_alpha(tf, 0.0, 0.0, NULL);
    sf_tf_add_alpha(tf, 40.0, 0.0, NULL);
    sf_tf_add_alpha(tf, 80.0, 0.1, NULL);
    sf_tf_add_alpha(tf, 255.0, 0.5, NULL);
}

static void workload_opts(sf_render_opts *o, int shade, int threads)
{
    sf_render_opts_default(o);
    o->width = o->height = IMG;
    o->et_threshold = 0.008;
    o->shading = shade;
    o->threads = threads;
}

/* ------------------------------------------------------------------ prep */

/* Values to 8 bits: kept when the volume already is 8-bit data, else mapped
 * linearly from [vmin, vmax] to [0, 255]; rounded either way. */
static void to_u8(sf_volume *v)
{
    size_t n = (size_t)v->dims[0] * v->dims[1] * v->dims[2];
    int is8 = v->vmin >= 0.0 && v->vmax <= 255.0;
    for (size_t i = 0; is8 && i < n; i++)
        is8 = v->data[i] == floorf(v->data[i]);
    double lo = is8 ? 0.0 : v->vmin, sc = is8 ? 1.0 : (v->vmax > v->vmin ? 255.0 / (v->vmax - v->vmin) : 0.0);
    for (size_t i = 0; i < n; i++) {
        double x = floor((v->data[i] - lo) * sc + 0.5);
        v->data[i] = (float)(x < 0.0 ? 0.0 : x > 255.0 ? 255.0 : x);
    }
    v->vmin = 0.0;
    v->vmax = 255.0;
}

static void rotate_about(const double axis[3], double deg, const double v[3], double out[3])
{
    double n = sqrt(axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]);
    double k[3] = {axis[0] / n, axis[1] / n, axis[2] / n}, th = deg * M_PI / 180.0, c = cos(th), s = sin(th);
    double kv = k[0] * v[0] + k[1] * v[1] + k[2] * v[2];
    double kx[3] = {k[1] * v[2] - k[2] * v[1], k[2] * v[0] - k[0] * v[2], k[0] * v[1] - k[1] * v[0]};
    for (int a = 0; a < 3; a++) /* Rodrigues */
        out[a] = v[a] * c + kx[a] * s + k[a] * kv * (1.0 - c);
}

static int write_case(const char *dir, const char *name, const sf_volume *v, const double dir0[3], const double up[3],
                      int frames)
{
    char path[4200];
    size_t n = (size_t)v->dims[0] * v->dims[1] * v->dims[2];
    unsigned char *u = malloc(n);
    if (!u)
        return fail("out of memory");
    for (size_t i = 0; i < n; i++)
        u[i] = (unsigned char)v->data[i];
    snprintf(path, sizeof path, "%s/%s.raw", dir, name);
    FILE *f = fopen(path, "wb");
    int ok = f && fwrite(u, 1, n, f) == n;
    free(u);
    if (f && fclose(f))
        ok = 0;
    if (!ok)
        return fail("cannot write the raw volume");
    snprintf(path, sizeof path, "%s/%s.txt", dir, name);
    f = fopen(path, "w");
    if (!f)
        return fail("cannot write the volume header");
    fprintf(f, "dims %d %d %d\nspacing %.17g %.17g %.17g\n", v->dims[0], v->dims[1], v->dims[2], v->spacing[0],
            v->spacing[1], v->spacing[2]);
    fclose(f);
    snprintf(path, sizeof path, "%s/%s.cam", dir, name);
    f = fopen(path, "w");
    if (!f)
        return fail("cannot write the cameras");
    for (int i = 0; i <= frames; i++) { /* frame 0 is the warm-up, 1..frames are timed */
        double d[3];
        sf_camera c;
        rotate_about(up, (double)i, dir0, d);
        sf_camera_fit(v->dims, v->spacing, d, up, 0, &c);
        fprintf(f, "%.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g\n", c.eye[0], c.eye[1], c.eye[2],
                c.target[0], c.target[1], c.target[2], c.up[0], c.up[1], c.up[2], c.view_height);
    }
    fclose(f);
    printf("%s %dx%dx%d spacing %g %g %g\n", name, v->dims[0], v->dims[1], v->dims[2], v->spacing[0], v->spacing[1],
           v->spacing[2]);
    return 0;
}

static int prep(int argc, char **argv)
{
    const char *data = "../shared/data", *out = NULL, *user[16];
    int nuser = 0, size = 256, frames = 20;
    for (int i = 0; i + 1 < argc; i += 2) {
        if (!strcmp(argv[i], "--data"))
            data = argv[i + 1];
        else if (!strcmp(argv[i], "--out"))
            out = argv[i + 1];
        else if (!strcmp(argv[i], "--size"))
            size = atoi(argv[i + 1]);
        else if (!strcmp(argv[i], "--frames"))
            frames = atoi(argv[i + 1]);
        else if (!strcmp(argv[i], "--volume") && nuser < 16)
            user[nuser++] = argv[i + 1];
        else
            return usage(stderr), 2;
    }
    if (!out || size < 2 || size > 1024 || frames < 1)
        return usage(stderr), 2;
    sf_err err;
    char path[4200];
    /* name, file (NULL: synthetic), view direction, up */
    static const struct {
        const char *name, *file;
        double dir[3], up[3];
    } cases[] = {
        {"ct_head", "headsq.nhdr", {0.3, -1.0, -0.15}, {0, 0, -1}},
        {"mr_head", "HeadMRVolume.mhd", {0.3, -1.0, 0.15}, {0, 0, 1}},
        {"iron_protein", "ironProt.vtk", {0.6, -0.7, 0.4}, {0, 0, 1}},
        {"ml256", NULL, {0.6, -0.7, 0.4}, {0, 0, 1}},
        {"ct_head256", "headsq.nhdr", {0.3, -1.0, -0.15}, {0, 0, -1}},
    };
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        sf_volume v;
        if (cases[k].file) {
            snprintf(path, sizeof path, "%s/%s", data, cases[k].file);
            if (sf_volume_load(path, &v, &err))
                return fail(err.msg);
            to_u8(&v);
            if (!strcmp(cases[k].name, "ct_head256")) { /* 8 bits first, then resampled and rounded */
                sf_volume r;
                if (sf_volume_resample_iso(&v, size, &r, &err))
                    return fail(err.msg);
                sf_volume_free(&v);
                v = r;
                to_u8(&v);
            }
        } else {
            sf_synth s;
            int dims[3] = {size, size, size};
            sf_synth_defaults(&s, SF_SYNTH_ML);
            if (sf_synth_make(&s, dims, &v, &err))
                return fail(err.msg);
            size_t n = (size_t)size * size * size;
            for (size_t i = 0; i < n; i++) /* f in [0, 1] to 8 bits */
                v.data[i] = (float)floor(v.data[i] * 255.0 + 0.5);
            v.vmin = 0.0;
            v.vmax = 255.0;
            to_u8(&v);
        }
        int rc = write_case(out, cases[k].name, &v, cases[k].dir, cases[k].up, frames);
        sf_volume_free(&v);
        if (rc)
            return rc;
    }
    for (int k = 0; k < nuser; k++) {
        sf_volume v;
        if (sf_volume_load_any(user[k], &v, &err))
            return fail(err.msg);
        to_u8(&v);
        const char *base = strrchr(user[k], '/');
        base = base ? base + 1 : user[k];
        char name[200];
        snprintf(name, sizeof name, "user_%s", base);
        for (char *c = name; *c; c++)
            if (*c == '.' || *c == ':')
                *c = '_';
        static const double d0[3] = {0.6, -0.7, 0.4}, up[3] = {0, 0, 1};
        int rc = write_case(out, name, &v, d0, up, frames);
        sf_volume_free(&v);
        if (rc)
            return rc;
    }
    return 0;
}

/* ------------------------------------------------------------------ a case */

typedef struct pcase {
    sf_volume v;
    int ncam;
    sf_camera cam[PEER_CAMERAS_MAX];
} pcase;

static int load_case(const char *base, pcase *pc)
{
    char path[4200];
    memset(pc, 0, sizeof *pc);
    snprintf(path, sizeof path, "%s.txt", base);
    FILE *f = fopen(path, "r");
    int dims[3];
    double sp[3];
    if (!f || fscanf(f, "dims %d %d %d spacing %lf %lf %lf", &dims[0], &dims[1], &dims[2], &sp[0], &sp[1], &sp[2]) != 6) {
        if (f)
            fclose(f);
        return fail("cannot read the case header (NAME.txt)");
    }
    fclose(f);
    snprintf(path, sizeof path, "%s.raw", base);
    sf_err err;
    if (sf_volume_load_raw(path, dims, SF_VOX_U8, 0, sp, &pc->v, &err))
        return fail(err.msg);
    snprintf(path, sizeof path, "%s.cam", base);
    f = fopen(path, "r");
    if (!f)
        return fail("cannot read the cameras (NAME.cam)");
    static double cams[PEER_CAMERAS_MAX][10];
    pc->ncam = peer_cameras_read("sf_peer", f, path, cams);
    fclose(f);
    if (pc->ncam < 0)
        return 1;
    for (int i = 0; i < pc->ncam; i++) {
        const double *c = cams[i];
        sf_camera *k = &pc->cam[i];
        memset(k, 0, sizeof *k);
        for (int j = 0; j < 3; j++) {
            k->eye[j] = c[j];
            k->target[j] = c[3 + j];
            k->up[j] = c[6 + j];
        }
        k->view_height = c[9];
    }
    return pc->ncam > 0 ? 0 : fail("no cameras in NAME.cam");
}

static int write_ppm(const char *path, const sf_fframe *f)
{
    FILE *o = fopen(path, "wb");
    if (!o)
        return fail("cannot write a PPM");
    fprintf(o, "P6\n%d %d\n255\n", f->width, f->height);
    for (int i = 0; i < f->width * f->height; i++)
        for (int c = 0; c < 3; c++) { /* over black: the display colour is Cgen */
            double x = f->px[(size_t)i * 4 + c];
            fputc(x <= 0.0 ? 0 : x >= 1.0 ? 255 : (int)(x * 255.0 + 0.5), o);
        }
    return fclose(o) ? fail("cannot write a PPM") : 0;
}

static int in_list(const char *list, int i)
{
    for (const char *p = list; p && *p;) {
        if (atoi(p) == i)
            return 1;
        p = strchr(p, ',');
        p = p ? p + 1 : NULL;
    }
    return 0;
}

static int render(int argc, char **argv)
{
    const char *cs = NULL, *save = NULL, *saves = "";
    int shade = -1, threads = 1, frames = 20, raw = 0, brick = 0, lut = 0, single = 0;
    for (int i = 0; i + 1 < argc; i += 2) {
        if (!strcmp(argv[i], "--case"))
            cs = argv[i + 1];
        else if (!strcmp(argv[i], "--shade"))
            shade = atoi(argv[i + 1]);
        else if (!strcmp(argv[i], "--threads"))
            threads = atoi(argv[i + 1]);
        else if (!strcmp(argv[i], "--frames"))
            frames = atoi(argv[i + 1]);
        else if (!strcmp(argv[i], "--save"))
            save = argv[i + 1];
        else if (!strcmp(argv[i], "--save-frames"))
            saves = argv[i + 1];
        else if (!strcmp(argv[i], "--raw"))
            raw = atoi(argv[i + 1]);
        else if (!strcmp(argv[i], "--brick"))
            brick = atoi(argv[i + 1]);
        else if (!strcmp(argv[i], "--lut"))
            lut = atoi(argv[i + 1]);
        else if (!strcmp(argv[i], "--precision") && (!strcmp(argv[i + 1], "double") || !strcmp(argv[i + 1], "single")))
            single = !strcmp(argv[i + 1], "single");
        else
            return usage(stderr), 2;
    }
    static pcase pc;
    if (!cs || shade < 0 || threads < 1 || load_case(cs, &pc))
        return cs ? 1 : (usage(stderr), 2);
    if (peer_frames_check("sf_peer", "--frames", frames, cs, pc.ncam))
        return 2;
    sf_tf tf;
    workload_tf(&tf);
    sf_render_opts o;
    workload_opts(&o, shade, threads);
    if (brick > 0)
        o.brick = brick;
    if (lut > 0)
        o.lut_size = lut;
    o.precision = single ? SF_PRECISION_SINGLE : SF_PRECISION_DOUBLE;
    sf_renderer *r;
    sf_err err;
    if (sf_renderer_new(&pc.v, &tf, &o, &r, &err))
        return fail(err.msg);
    double cpu_min = INFINITY;
    frame_times ft;
    if (frame_times_init(&ft, frames))
        return fail("out of memory");
    sf_render_stats sum;
    memset(&sum, 0, sizeof sum);
    for (int i = 0; i <= frames; i++) { /* frame 0: warm-up (makes the block copy) */
        sf_fframe f;
        double t0 = now_ms(), c0 = cpu_ms();
        if (sf_render_blocks(r, &pc.cam[i], NULL, &f, &err))
            return fail(err.msg);
        double t = now_ms() - t0, ct = cpu_ms() - c0;
        if (i > 0) {
            sf_render_stats st;
            sf_renderer_stats(r, &st);
            if (frame_times_add(&ft, t, ct))
                return fail("more timed frames than --frames");
            cpu_min = ct < cpu_min ? ct : cpu_min;
            sum.rays += st.rays;
            sum.samples += st.samples;
            sum.classified += st.classified;
            sum.skipped += st.skipped;
            sum.terminated += st.terminated;
        }
        if (save && in_list(saves, i)) {
            char path[4200];
            snprintf(path, sizeof path, "%s/frame%03d.ppm", save, i);
            if (write_ppm(path, &f))
                return 1;
            if (raw) { /* the float semiframe itself, for bit-for-bit comparisons */
                snprintf(path, sizeof path, "%s/frame%03d.f64", save, i);
                FILE *fr = fopen(path, "wb");
                size_t np = (size_t)f.width * (size_t)f.height * 4;
                if (!fr || fwrite(f.px, sizeof *f.px, np, fr) != np || fclose(fr))
                    return fail("cannot write a raw frame");
            }
        }
        sf_fframe_free(&f);
    }
    printf("ms_per_frame %.3f\ncpu_ms_per_frame %.3f\ncpu_ms_min_frame %.3f\n", frame_times_median(ft.wall, ft.n),
           frame_times_median(ft.cpu, ft.n), cpu_min);
    frame_times_free(&ft);
    printf("per_frame rays %lld lattice_points %lld classified %lld skipped %lld terminated %lld\n",
           sum.rays / frames, sum.samples / frames, sum.classified / frames, sum.skipped / frames,
           sum.terminated / frames);
    sf_renderer_free(r);
    sf_volume_free(&pc.v);
    return 0;
}

static int truth(int argc, char **argv)
{
    const char *cs = NULL, *out = NULL;
    int shade = -1, frame = -1;
    for (int i = 0; i + 1 < argc; i += 2) {
        if (!strcmp(argv[i], "--case"))
            cs = argv[i + 1];
        else if (!strcmp(argv[i], "--shade"))
            shade = atoi(argv[i + 1]);
        else if (!strcmp(argv[i], "--frame"))
            frame = atoi(argv[i + 1]);
        else if (!strcmp(argv[i], "--out"))
            out = argv[i + 1];
        else
            return usage(stderr), 2;
    }
    static pcase pc;
    if (!cs || !out || shade < 0 || frame < 0)
        return usage(stderr), 2;
    if (load_case(cs, &pc))
        return 1;
    if (frame >= pc.ncam)
        return fail("no such frame");
    sf_tf tf;
    workload_tf(&tf);
    sf_render_opts o;
    workload_opts(&o, shade, 0);
    double minsp = fmin(pc.v.spacing[0], fmin(pc.v.spacing[1], pc.v.spacing[2]));
    o.step = minsp / GT_DIV;
    o.et_threshold = 0.0;
    o.lut_size = GT_LUT;
    sf_renderer *r;
    sf_err err;
    sf_fframe f;
    if (sf_renderer_new(&pc.v, &tf, &o, &r, &err) || sf_render_blocks(r, &pc.cam[frame], NULL, &f, &err))
        return fail(err.msg);
    FILE *fo = fopen(out, "wb");
    int ok = fo != NULL;
    for (int i = 0; ok && i < f.width * f.height; i++)
        ok = fwrite(f.px + (size_t)i * 4, sizeof(double), 3, fo) == 3;
    if (fo && fclose(fo))
        ok = 0;
    sf_fframe_free(&f);
    sf_renderer_free(r);
    sf_volume_free(&pc.v);
    return ok ? 0 : fail("cannot write the truth file");
}

/* The next header number of a PPM, skipping white space and # comments (VTK's
 * writer puts one in); consumes the single white space character after it. */
static int ppm_int(FILE *f, int *out)
{
    int c = fgetc(f);
    for (;;) {
        while (c == ' ' || c == '\n' || c == '\r' || c == '\t')
            c = fgetc(f);
        if (c != '#')
            break;
        while (c != '\n' && c != EOF)
            c = fgetc(f);
    }
    if (c < '0' || c > '9')
        return 0;
    int v = 0;
    for (; c >= '0' && c <= '9'; c = fgetc(f))
        v = v * 10 + (c - '0');
    *out = v;
    return c == ' ' || c == '\n' || c == '\r' || c == '\t';
}

static int psnr(int argc, char **argv)
{
    if (argc != 2)
        return usage(stderr), 2;
    size_t n = (size_t)IMG * IMG * 3;
    double *gt = malloc(n * sizeof *gt);
    unsigned char *im = malloc(n);
    FILE *f = fopen(argv[0], "rb");
    int ok = gt && im && f && fread(gt, sizeof *gt, n, f) == n;
    if (f)
        fclose(f);
    f = fopen(argv[1], "rb");
    int w = 0, h = 0, mx = 0;
    ok = ok && f && fgetc(f) == 'P' && fgetc(f) == '6' && ppm_int(f, &w) && ppm_int(f, &h) && ppm_int(f, &mx) &&
         w == IMG && h == IMG && mx == 255 && fread(im, 1, n, f) == n;
    if (f)
        fclose(f);
    if (!ok) {
        free(gt);
        free(im);
        return fail("cannot read the truth file or the 512x512 PPM");
    }
    double se = 0.0;
    for (size_t i = 0; i < n; i++) {
        double t = gt[i] < 0.0 ? 0.0 : gt[i] > 1.0 ? 1.0 : gt[i], d = (double)im[i] / 255.0 - t;
        se += d * d;
    }
    printf("mse %.9g psnr %.3f\n", se / (double)n, se > 0.0 ? 10.0 * log10((double)n / se) : 999.0);
    free(gt);
    free(im);
    return 0;
}

int main(int argc, char **argv)
{
    if (argc < 2 || !strcmp(argv[1], "--help")) {
        usage(argc < 2 ? stderr : stdout);
        return argc < 2 ? 2 : 0;
    }
    if (!strcmp(argv[1], "prep"))
        return prep(argc - 2, argv + 2);
    if (!strcmp(argv[1], "render"))
        return render(argc - 2, argv + 2);
    if (!strcmp(argv[1], "truth"))
        return truth(argc - 2, argv + 2);
    if (!strcmp(argv[1], "psnr"))
        return psnr(argc - 2, argv + 2);
    usage(stderr);
    return 2;
}
