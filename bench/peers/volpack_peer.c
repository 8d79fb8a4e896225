/* volpack_peer.c — VolPack's side of the peer comparison (`make bench-peers`):
 * Lacroute's shear-warp on a classified (run-length encoded) volume.
 *
 *   volpack_peer CASE SHADE FRAMES SAVE_DIR SAVE_FRAMES
 *
 * Reads a case written by `sf_peer prep` (NAME.raw, NAME.txt, NAME.cam), renders the
 * workload of bench/peers/sf_peer.c and prints "ms_per_frame X" (wall, the median
 * of frames 1..FRAMES after the untimed frame 0, frame_times.h; per frame: the view,
 * the shading table for the headlight, the render), "cpu_ms_per_frame X" and "classify_ms X" (gradients,
 * normals and the run-length encoding, once); writes SAVE_DIR/frameNNN.ppm for the
 * listed frames.
 *
 * What VolPack does differently, by design: it classifies and shades the voxels
 * (pre-classification, 8-bit opacities, a shading table indexed by a 13-bit encoded
 * normal), samples each slice of the principal axis bilinearly (so the step along
 * a ray is one slice, 1/cos of the angle to that axis), corrects opacity for that
 * step, and runs on one thread.
 *
 * The view: a voxel (i,j,k) of VolPack's object space sits at ((i,j,k) - N/2) /
 * max(N) (the volume centred, its largest side of length 1); the model matrix
 * takes it to the peers' world (voxel * spacing), the view matrix to the camera's
 * frame (x right, y up, z away from the viewer), and the parallel window is the
 * camera's view_height square.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <volpack.h>

#include "frame_times.h"
#include "peer_cameras.h"

#define IMG 512

typedef struct voxel {
    unsigned short normal;
    unsigned char scalar;
    unsigned char grad;
} voxel;

enum { F_NORMAL = 0, F_SCALAR = 1, F_GRAD = 2 };

static double clock_ms(clockid_t id)
{
    struct timespec t;
    clock_gettime(id, &t);
    return 1e3 * (double)t.tv_sec + 1e-6 * (double)t.tv_nsec;
}
static double now_ms(void) { return clock_ms(CLOCK_MONOTONIC); }

static int check(vpContext *vpc, vpResult r, const char *what)
{
    if (r == VP_OK)
        return 0;
    (void)vpc;
    fprintf(stderr, "volpack_peer: %s: %s\n", what, vpGetErrorString(r));
    return 1;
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

/* The workload's opacity per voxel: 0:0 40:0 80:0.1 255:0.5, piecewise linear. */
static double opacity(double v)
{
    if (v <= 40.0)
        return 0.0;
    if (v <= 80.0)
        return 0.1 * (v - 40.0) / 40.0;
    return 0.1 + 0.4 * (v - 80.0) / 175.0;
}

static void normalize(double v[3])
{
    double n = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    for (int a = 0; a < 3; a++)
        v[a] /= n;
}

static void cross(const double a[3], const double b[3], double c[3])
{
    c[0] = a[1] * b[2] - a[2] * b[1];
    c[1] = a[2] * b[0] - a[0] * b[2];
    c[2] = a[0] * b[1] - a[1] * b[0];
}

/* A case: the volume's dims, spacing and 8-bit values, and its cameras (eye, target,
 * up, view height: 10 numbers a line). */
typedef struct peer_case {
    int dims[3];
    double sp[3];
    size_t n;
    unsigned char *sc;
    int ncam;
    double cams[PEER_CAMERAS_MAX][10];
} peer_case;

static int read_case(const char *cs, peer_case *pc)
{
    char path[4200];
    snprintf(path, sizeof path, "%s.txt", cs);
    FILE *f = fopen(path, "r");
    int ok = f && fscanf(f, "dims %d %d %d spacing %lf %lf %lf", &pc->dims[0], &pc->dims[1], &pc->dims[2], &pc->sp[0],
                         &pc->sp[1], &pc->sp[2]) == 6;
    if (f)
        fclose(f);
    if (!ok) {
        fprintf(stderr, "volpack_peer: cannot read %s\n", path);
        return 1;
    }
    pc->n = (size_t)pc->dims[0] * pc->dims[1] * pc->dims[2];
    pc->sc = malloc(pc->n);
    snprintf(path, sizeof path, "%s.raw", cs);
    f = fopen(path, "rb");
    ok = pc->sc && f && fread(pc->sc, 1, pc->n, f) == pc->n;
    if (f)
        fclose(f);
    if (!ok) {
        fprintf(stderr, "volpack_peer: cannot read %s\n", path);
        return 1;
    }
    snprintf(path, sizeof path, "%s.cam", cs);
    f = fopen(path, "r");
    if (!f) {
        fprintf(stderr, "volpack_peer: cannot read %s\n", path);
        return 1;
    }
    pc->ncam = peer_cameras_read("volpack_peer", f, path, pc->cams);
    fclose(f);
    if (pc->ncam < 0)
        return 1;
    if (pc->ncam < 1) {
        fprintf(stderr, "volpack_peer: no cameras in %s\n", path);
        return 1;
    }
    return 0;
}

/* The voxel layout, the normals (shaded) or the grey value in the normal field
 * (unshaded: VolPack's colour table is indexed by it), the classification. */
static int classify(vpContext *vpc, const peer_case *pc, voxel *vox, int shade)
{
    const int *dims = pc->dims;
    size_t n = pc->n;
    voxel *dummy = vox;
    int rc = check(vpc, vpSetVolumeSize(vpc, dims[0], dims[1], dims[2]), "volume size") ||
             check(vpc, vpSetVoxelSize(vpc, sizeof(voxel), 3, 2, 1), "voxel size") ||
             check(vpc, vpSetVoxelField(vpc, F_NORMAL, sizeof dummy->normal, (int)vpFieldOffset(dummy, normal), VP_NORM_MAX),
                   "normal field") ||
             check(vpc, vpSetVoxelField(vpc, F_SCALAR, sizeof dummy->scalar, (int)vpFieldOffset(dummy, scalar), VP_SCALAR_MAX),
                   "scalar field") ||
             check(vpc, vpSetVoxelField(vpc, F_GRAD, sizeof dummy->grad, (int)vpFieldOffset(dummy, grad), VP_GRAD_MAX),
                   "gradient field") ||
             check(vpc, vpSetRawVoxels(vpc, vox, (int)(n * sizeof *vox), sizeof(voxel), (int)sizeof(voxel) * dims[0],
                                       (int)sizeof(voxel) * dims[0] * dims[1]),
                   "raw voxels");
    if (rc)
        return 1;
    static float opac[VP_SCALAR_MAX + 1];
    for (int v = 0; v <= VP_SCALAR_MAX; v++)
        opac[v] = (float)opacity(v);
    if (shade) {
        rc = check(vpc, vpVolumeNormals(vpc, pc->sc, (int)n, F_SCALAR, F_GRAD, F_NORMAL), "normals");
    } else {
        for (size_t i = 0; i < n; i++) {
            vox[i].normal = pc->sc[i];
            vox[i].scalar = pc->sc[i];
            vox[i].grad = 0;
        }
    }
    return rc || check(vpc, vpSetClassifierTable(vpc, 0, F_SCALAR, opac, sizeof opac), "classifier table") ||
           check(vpc, vpSetd(vpc, VP_MIN_VOXEL_OPACITY, 1e-4), "min voxel opacity") ||
           check(vpc, vpClassifyVolume(vpc), "classify");
}

/* Colour (VolPack's colours are in 0..255): the grey ramp by value; shaded, two materials
 * weighted by value/255: material 0 (ka, kd, ks) and material 1 (ks only), which gives
 * grey * (ka + kd N.L) + ks (N.H)^n, the renderer's Blinn-Phong. */
static int shading(vpContext *vpc, int shade, unsigned char *img)
{
    static float grey[VP_NORM_MAX + 1], weights[VP_SCALAR_MAX + 1][2];
    static float shade_table[VP_NORM_MAX + 1][2];
    for (int v = 0; v <= VP_SCALAR_MAX; v++) {
        grey[v] = (float)v;
        weights[v][0] = (float)v / 255.0f;
        weights[v][1] = 1.0f - (float)v / 255.0f;
    }
    const double K = 1.0; /* vpShadeTable scales to 0..255 itself */
    int rc;
    if (shade)
        rc = check(vpc,
                   vpSetLookupShader(vpc, 1, 2, F_NORMAL, &shade_table[0][0], sizeof shade_table, F_SCALAR, &weights[0][0],
                                     sizeof weights),
                   "lookup shader") ||
             check(vpc, vpSetMaterial(vpc, VP_MATERIAL0, VP_AMBIENT, VP_BOTH_SIDES, 0.3 * K, 0.3 * K, 0.3 * K), "material") ||
             check(vpc, vpSetMaterial(vpc, VP_MATERIAL0, VP_DIFFUSE, VP_BOTH_SIDES, 0.7 * K, 0.7 * K, 0.7 * K), "material") ||
             check(vpc, vpSetMaterial(vpc, VP_MATERIAL0, VP_SPECULAR, VP_BOTH_SIDES, 0.2 * K, 0.2 * K, 0.2 * K), "material") ||
             check(vpc, vpSetMaterial(vpc, VP_MATERIAL0, VP_SHINYNESS, VP_BOTH_SIDES, 20.0, 0.0, 0.0), "material") ||
             check(vpc, vpSetMaterial(vpc, VP_MATERIAL1, VP_AMBIENT, VP_BOTH_SIDES, 0.0, 0.0, 0.0), "material") ||
             check(vpc, vpSetMaterial(vpc, VP_MATERIAL1, VP_DIFFUSE, VP_BOTH_SIDES, 0.0, 0.0, 0.0), "material") ||
             check(vpc, vpSetMaterial(vpc, VP_MATERIAL1, VP_SPECULAR, VP_BOTH_SIDES, 0.2 * K, 0.2 * K, 0.2 * K), "material") ||
             check(vpc, vpSetMaterial(vpc, VP_MATERIAL1, VP_SHINYNESS, VP_BOTH_SIDES, 20.0, 0.0, 0.0), "material") ||
             check(vpc, vpEnable(vpc, VP_LIGHT0, 1), "light") ||
             check(vpc, vpEnable(vpc, VP_LIGHT_BOTH_SIDES, 1), "two-sided light");
    else
        rc = check(vpc, vpSetLookupShader(vpc, 1, 1, F_NORMAL, grey, sizeof grey, 0, NULL, 0), "lookup shader");
    return rc || check(vpc, vpSetImage(vpc, img, IMG, IMG, IMG, VP_LUMINANCE), "image") ||
           check(vpc, vpSetd(vpc, VP_MAX_RAY_OPACITY, 1.0 - 0.008), "early termination");
}

/* One frame from camera c: object -> voxel (o * maxn + N/2) -> world (voxel * spacing);
 * world -> eye: rows right, up, forward (VolPack's viewer looks along +z), about the
 * target; the headlight in eye coordinates, towards the viewer. */
static int render_frame(vpContext *vpc, const peer_case *pc, const double *c, int shade)
{
    const int *dims = pc->dims;
    int maxn = dims[0] > dims[1] ? dims[0] : dims[1];
    maxn = dims[2] > maxn ? dims[2] : maxn;
    double fwd[3] = {c[3] - c[0], c[4] - c[1], c[5] - c[2]}, up[3] = {c[6], c[7], c[8]}, right[3], upv[3];
    normalize(fwd);
    cross(fwd, up, right);
    normalize(right);
    cross(right, fwd, upv);
    vpMatrix4 model = {{0}}, view = {{0}};
    for (int a = 0; a < 3; a++) {
        model[a][a] = (double)maxn * pc->sp[a];
        model[a][3] = 0.5 * (double)dims[a] * pc->sp[a];
    }
    model[3][3] = 1.0;
    for (int a = 0; a < 3; a++) {
        view[0][a] = right[a];
        view[1][a] = upv[a];
        view[2][a] = fwd[a];
    }
    for (int r = 0; r < 3; r++)
        view[r][3] = -(view[r][0] * c[3] + view[r][1] * c[4] + view[r][2] * c[5]);
    view[3][3] = 1.0;
    double h = 0.5 * c[9];
    int rc = check(vpc, vpCurrentMatrix(vpc, VP_MODEL), "model") || check(vpc, vpSetMatrix(vpc, model), "model") ||
             check(vpc, vpCurrentMatrix(vpc, VP_VIEW), "view") || check(vpc, vpSetMatrix(vpc, view), "view") ||
             check(vpc, vpCurrentMatrix(vpc, VP_PROJECT), "projection") || check(vpc, vpIdentityMatrix(vpc), "projection") ||
             check(vpc, vpWindow(vpc, VP_PARALLEL, -h, h, -h, h, -10.0 * h, 10.0 * h), "window");
    if (!rc && shade)
        rc = check(vpc, vpCurrentMatrix(vpc, VP_VIEW), "view") || check(vpc, vpIdentityMatrix(vpc), "view") ||
             check(vpc, vpSetLight(vpc, VP_LIGHT0, VP_DIRECTION, 0.0, 0.0, -1.0), "light") ||
             check(vpc, vpSetLight(vpc, VP_LIGHT0, VP_COLOR, 1.0, 1.0, 1.0), "light") ||
             check(vpc, vpSetMatrix(vpc, view), "view") || check(vpc, vpShadeTable(vpc), "shade table");
    return rc || check(vpc, vpRenderClassifiedVolume(vpc), "render");
}

static int save_ppm(const char *dir, int i, const unsigned char *img)
{
    char path[4200];
    snprintf(path, sizeof path, "%s/frame%03d.ppm", dir, i);
    FILE *f = fopen(path, "wb");
    if (!f)
        return 1;
    fprintf(f, "P6\n%d %d\n255\n", IMG, IMG);
    for (int y = 0; y < IMG; y++) /* VolPack's row 0 is the bottom */
        for (int x = 0; x < IMG; x++)
            for (int ch = 0; ch < 3; ch++)
                fputc(img[(size_t)(IMG - 1 - y) * IMG + (size_t)x], f);
    return fclose(f) != 0;
}

int main(int argc, char **argv)
{
    if (argc != 6) {
        fprintf(stderr, "usage: volpack_peer CASE SHADE FRAMES SAVE_DIR SAVE_FRAMES\n");
        return 2;
    }
    const char *save = argv[4], *saves = argv[5];
    int shade = atoi(argv[2]), frames = atoi(argv[3]);
    static peer_case pc;
    if (read_case(argv[1], &pc))
        return 1;
    if (peer_frames_check("volpack_peer", "FRAMES", frames, argv[1], pc.ncam))
        return 2;
    voxel *vox = malloc(pc.n * sizeof *vox);
    if (!vox)
        return 1;
    vpContext *vpc = vpCreateContext();
    double t0 = now_ms();
    if (classify(vpc, &pc, vox, shade))
        return 1;
    double classify_ms = now_ms() - t0;
    static unsigned char img[IMG * IMG];
    if (shading(vpc, shade, img))
        return 1;
    frame_times ft;
    if (frame_times_init(&ft, frames))
        return 1;
    for (int i = 0; i <= frames; i++) {
        double t1 = now_ms(), c1 = clock_ms(CLOCK_PROCESS_CPUTIME_ID);
        if (render_frame(vpc, &pc, pc.cams[i], shade))
            return 1;
        if (i > 0 && frame_times_add(&ft, now_ms() - t1, clock_ms(CLOCK_PROCESS_CPUTIME_ID) - c1)) {
            fprintf(stderr, "volpack_peer: more timed frames than FRAMES\n");
            return 1;
        }
        if (in_list(saves, i) && save_ppm(save, i, img))
            return 1;
    }
    printf("ms_per_frame %.3f\ncpu_ms_per_frame %.3f\nclassify_ms %.1f\n", frame_times_median(ft.wall, ft.n),
           frame_times_median(ft.cpu, ft.n), classify_ms);
    frame_times_free(&ft);
    vpDestroyContext(vpc);
    free(pc.sc);
    free(vox);
    return 0;
}
