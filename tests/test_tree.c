/* test_tree.c — the k-d tree's shape and the C model of the tree (docs/tree.md).
 *
 *   shape       the hierarchy obeys DESIGN.md's split rule, checked region by region
 *               by an independent walk; chips = leaves - 1; depth = sum over axes of
 *               ceil(log2 g_a), which is >= ceil(log2 N) and larger for some grids
 *   order       the double tree composite equals sequential front-to-back compositing
 *               along every ray of a real parallel or perspective camera through the
 *               block grid (leaves non-identity only where the ray crosses the block),
 *               for oblique and axis views and for eyes outside, inside and on a
 *               split plane; a flipped front bit on the root breaks it
 *   model       the bit-exact tree equals an independent recursive evaluation, every
 *               flipped front bit changes it, Z mode returns the nearest leaf with ties
 *               to the frontmost, the fixed-point tree stays within its error bound
 *   cull        a culled tree is bit-identical to the full tree with identity leaves
 *               (ROUND=1), and the difference under ROUND=0 is reported
 *   stream      stream encode/decode round trip for every W
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sf_check.h"
#include "sf_arith.h"
#include "sf_frame.h"
#include "sf_kd.h"
#include "sf_randframe.h"
#include "sf_tree.h"

static const int GRIDS[][3] = {{1, 1, 1}, {2, 1, 1}, {3, 1, 1}, {5, 1, 1}, {7, 1, 1}, {2, 2, 2},
                               {3, 3, 3}, {2, 3, 5}, {4, 4, 4}, {8, 4, 2}, {1, 6, 1}, {3, 2, 7}};
#define NGRIDS ((int)(sizeof GRIDS / sizeof GRIDS[0]))

static int clog2(int n)
{
    int d = 0;
    while ((1 << d) < n)
        d++;
    return d;
}

/* ------------------------------------------------------------------ shape */

/* Independent check of node k against the split rule for region [lo,hi); returns the
 * number of problems and appends the leaves' blocks in order to *order. */
static int walk(const sf_kd *kd, int k, const int lo[3], const int hi[3], int *order, int *no, int depth)
{
    const sf_kd_node *n = &kd->node[k];
    int bad = 0;
    for (int a = 0; a < 3; a++)
        bad += n->glo[a] != lo[a] || n->ghi[a] != hi[a];
    bad += n->depth != depth;
    int ext[3] = {hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]};
    if (ext[0] * ext[1] * ext[2] == 1) {
        bad += !n->leaf || n->block != lo[0] + kd->grid[0] * (lo[1] + kd->grid[1] * lo[2]);
        order[(*no)++] = n->block;
        return bad;
    }
    if (n->leaf)
        return bad + 1;
    int axis = 0; /* the most blocks; ties x, then y, then z */
    if (ext[1] > ext[axis])
        axis = 1;
    if (ext[2] > ext[axis])
        axis = 2;
    int mid = lo[axis] + ext[axis] / 2;
    bad += n->axis != axis || n->split_block != mid;
    int lhi[3] = {hi[0], hi[1], hi[2]}, hlo[3] = {lo[0], lo[1], lo[2]};
    lhi[axis] = mid;
    hlo[axis] = mid;
    bad += walk(kd, n->low, lo, lhi, order, no, depth + 1);
    bad += walk(kd, n->high, hlo, hi, order, no, depth + 1);
    return bad;
}

static void test_shape(void)
{
    int bad_rule = 0, bad_count = 0, bad_depth = 0, deeper = 0, checked = 0;
    char deeper_list[256] = "";
    uint64_t rs = 99;
    for (int g = 0; g < NGRIDS + 40; g++) {
        int grid[3];
        if (g < NGRIDS)
            memcpy(grid, GRIDS[g], sizeof grid);
        else
            for (int a = 0; a < 3; a++)
                grid[a] = 1 + (int)sf_rand_below(&rs, 9);
        sf_kd kd;
        sf_err err;
        if (sf_kd_build(&kd, grid, NULL, &err)) {
            check(0, "tree shape build", "%s", err.msg);
            continue;
        }
        int *order = malloc((size_t)kd.nblocks * sizeof *order), no = 0;
        int lo[3] = {0, 0, 0};
        bad_rule += walk(&kd, 0, lo, grid, order, &no, 0) + (no != kd.nblocks);
        bad_count += kd.nchips != kd.nleaves - 1 || kd.nleaves != kd.nblocks || kd.nnodes != 2 * kd.nleaves - 1;
        int formula = clog2(grid[0]) + clog2(grid[1]) + clog2(grid[2]);
        bad_depth += kd.depth != formula || kd.depth < clog2(kd.nleaves) || kd.depth > clog2(kd.nleaves) + 2;
        if (kd.depth > clog2(kd.nleaves)) {
            deeper++;
            if (g < NGRIDS) {
                size_t L = strlen(deeper_list);
                snprintf(deeper_list + L, sizeof deeper_list - L, " %dx%dx%d(%d>%d)", grid[0], grid[1], grid[2],
                         kd.depth, clog2(kd.nleaves));
            }
        }
        checked++;
        free(order);
        sf_kd_free(&kd);
    }
    check(bad_rule == 0, "tree shape split rule", "%d grids, every node's region, axis and split match DESIGN.md's "
          "rule (independent walk), %d problems", checked, bad_rule);
    check(bad_count == 0, "tree shape chip count", "chips = leaves - 1 on %d grids, %d problems", checked, bad_count);
    check(bad_depth == 0, "tree shape depth", "depth = sum_a ceil(log2 g_a), within ceil(log2 N) .. ceil(log2 N)+2, on %d grids; deeper than "
          "ceil(log2 N) on %d of them, e.g.%s", checked, deeper, deeper_list);
    /* the claim "depth = ceil(log2 N)" (paper, issue text) is false for 2x3x5: the
     * check above would report it */
    sf_kd kd;
    int g235[3] = {2, 3, 5};
    sf_kd_build(&kd, g235, NULL, NULL);
    check(kd.depth == 6 && clog2(30) == 5, "tree shape depth claim can fail",
          "2x3x5: depth %d, ceil(log2 30) = %d: a check of depth == ceil(log2 N) fails here", kd.depth, clog2(30));
    sf_kd_free(&kd);

    /* culled: one leaf per kept block, chips = kept - 1, no deeper than the full tree */
    int bad = 0, trials = 0;
    for (int g = 0; g < NGRIDS; g++)
        for (int r = 0; r < 6; r++) {
            int nb = GRIDS[g][0] * GRIDS[g][1] * GRIDS[g][2], kept = 0;
            unsigned char *keep = calloc((size_t)nb, 1);
            for (int b = 0; b < nb; b++)
                kept += keep[b] = (unsigned char)(sf_rand_below(&rs, 3) != 0);
            if (!kept)
                kept = keep[0] = 1;
            sf_kd full, cut;
            sf_kd_build(&full, GRIDS[g], NULL, NULL);
            sf_kd_build(&cut, GRIDS[g], keep, NULL);
            bad += cut.nleaves != kept || cut.nchips != kept - 1 || cut.depth > full.depth;
            for (int i = 0; i < cut.nleaves; i++)
                bad += !keep[cut.node[cut.leaf_node[i]].block];
            trials++;
            sf_kd_free(&full);
            sf_kd_free(&cut);
            free(keep);
        }
    check(bad == 0, "tree shape culled", "%d random keep-masks: leaves = kept blocks, chips = kept - 1, depth <= "
          "full depth; %d problems", trials, bad);
}

/* ------------------------------------------------------------------ order (geometry) */

/* Ray-box overlap on the half-open box [lo,hi): the interval of t >= tmin where
 * o + t d is inside; a zero direction component is inside iff lo <= o < hi. */
static int ray_box(const double o[3], const double d[3], const int lo[3], const int hi[3], double tmin, double *t0,
                   double *t1)
{
    double a = tmin, b = INFINITY;
    for (int k = 0; k < 3; k++) {
        if (d[k] == 0.0) {
            if (!(o[k] >= lo[k] && o[k] < hi[k]))
                return 0;
            continue;
        }
        double ta = (lo[k] - o[k]) / d[k], tb = (hi[k] - o[k]) / d[k];
        if (ta > tb) {
            double s = ta;
            ta = tb;
            tb = s;
        }
        if (ta > a)
            a = ta;
        if (tb < b)
            b = tb;
    }
    *t0 = a;
    *t1 = b;
    return b - a > 1e-9;
}

typedef struct camera {
    int persp;
    double dir[3]; /* parallel: view direction; perspective: centre of view */
    double eye[3];
    char name[64];
} camera;

static void normalize(double v[3])
{
    double l = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    for (int k = 0; k < 3; k++)
        v[k] /= l;
}

static void cross(const double a[3], const double b[3], double c[3])
{
    c[0] = a[1] * b[2] - a[2] * b[1];
    c[1] = a[2] * b[0] - a[0] * b[2];
    c[2] = a[0] * b[1] - a[1] * b[0];
}

/* Ray of pixel (x,y) of an R x R image. */
static void pixel_ray(const camera *c, const int dims[3], int x, int y, int res, double o[3], double d[3],
                      double *tmin)
{
    double ctr[3] = {dims[0] / 2.0, dims[1] / 2.0, dims[2] / 2.0};
    double rad = 0.5 * sqrt((double)dims[0] * dims[0] + (double)dims[1] * dims[1] + (double)dims[2] * dims[2]);
    double f[3] = {c->dir[0], c->dir[1], c->dir[2]}, up[3] = {0.3141, 1, 0.2718}, u[3], v[3];
    normalize(f);
    cross(f, up, u);
    normalize(u);
    cross(u, f, v);
    double sx = (x + 0.5) / res * 2 - 1, sy = (y + 0.5) / res * 2 - 1;
    if (!c->persp) {
        for (int k = 0; k < 3; k++) {
            o[k] = ctr[k] - 3 * rad * f[k] + rad * (sx * u[k] + sy * v[k]);
            d[k] = f[k];
        }
        *tmin = -INFINITY;
    } else {
        /* a wide field of view, so that eyes inside see most of the grid */
        for (int k = 0; k < 3; k++) {
            o[k] = c->eye[k];
            d[k] = f[k] + 1.6 * (sx * u[k] + sy * v[k]);
        }
        *tmin = 0.0;
    }
}

/* One grid and camera: builds leaves that are non-identity exactly where the ray
 * crosses the block, composites them with the tree (double) and sequentially along
 * each ray, and returns the largest difference. flip >= 0 flips that chip's bit. */
static double order_case(const sf_kd *kd, const int dims[3], const camera *c, int res, int flip, uint64_t seed,
                         double *fixed_err_lsb, int w)
{
    int n = kd->nleaves;
    size_t np = (size_t)res * res;
    double **lv = malloc((size_t)n * sizeof *lv);
    for (int i = 0; i < n; i++)
        lv[i] = malloc(np * SF_LANES * sizeof **lv);
    double *seq = malloc(np * SF_LANES * sizeof *seq), *tree = malloc(np * SF_LANES * sizeof *tree);
    double *t0s = malloc((size_t)n * sizeof *t0s);
    int *hit = malloc((size_t)n * sizeof *hit);
    uint64_t rs = seed;
    /* quantized copies, for the fixed-point tree's error */
    sf_frame *qf = calloc((size_t)n, sizeof *qf);
    for (int i = 0; i < n; i++)
        sf_frame_init(&qf[i], res, res, w, SF_MODE_VOLUME, NULL);
    uint32_t m = sf_max(w);
    for (size_t p = 0; p < np; p++) {
        double o[3], d[3], tmin;
        pixel_ray(c, dims, (int)(p % (size_t)res), (int)(p / (size_t)res), res, o, d, &tmin);
        for (int i = 0; i < n; i++) {
            int lo[3], hi[3];
            sf_kd_block_box(kd->grid, dims, kd->node[kd->leaf_node[i]].block, lo, hi);
            double t1;
            hit[i] = ray_box(o, d, lo, hi, tmin, &t0s[i], &t1);
            uint32_t *q = sf_frame_pixel(&qf[i], (int)(p % (size_t)res), (int)(p / (size_t)res));
            if (hit[i]) {
                /* a random partially transparent block sample, C <= 1-T, on the W-bit grid */
                q[3] = sf_rand_below(&rs, m + 1);
                for (int k = 0; k < 3; k++)
                    q[k] = sf_rand_below(&rs, m - q[3] + 1);
            }
            for (int k = 0; k < 4; k++)
                lv[i][p * 4 + k] = sf_unorm_to_double(q[k], w);
        }
        /* sequential front to back in order of entry along the ray */
        double acc[4] = {0, 0, 0, 1};
        for (;;) {
            int best = -1;
            for (int i = 0; i < n; i++)
                if (hit[i] && (best < 0 || t0s[i] < t0s[best]))
                    best = i;
            if (best < 0)
                break;
            hit[best] = 0;
            double out[4];
            sf_over_ref(acc, lv[best] + p * 4, out);
            memcpy(acc, out, sizeof acc);
        }
        memcpy(seq + p * 4, acc, sizeof acc);
    }
    unsigned char *front = calloc((size_t)(kd->nchips + 1), 1);
    sf_kd_fronts(kd, dims, c->dir, c->persp ? c->eye : NULL, front);
    if (flip >= 0)
        front[flip] ^= 1;
    sf_tree_composite_ref(kd, (const double *const *)lv, np, front, SF_MODE_VOLUME, tree, NULL);
    double maxd = 0;
    for (size_t k = 0; k < np * 4; k++)
        maxd = fmax(maxd, fabs(seq[k] - tree[k]));
    if (fixed_err_lsb) {
        const sf_frame **lp = malloc((size_t)n * sizeof *lp);
        for (int i = 0; i < n; i++)
            lp[i] = &qf[i];
        sf_frame root;
        sf_chip_cfg cc = {w, 1};
        sf_tree_composite(kd, lp, front, SF_MODE_VOLUME, cc, &root, NULL, NULL, NULL);
        double e = 0;
        for (size_t k = 0; k < np * 4; k++)
            e = fmax(e, fabs((double)root.px[k] - seq[k] * m));
        *fixed_err_lsb = e;
        sf_frame_free(&root);
        free(lp);
    }
    for (int i = 0; i < n; i++) {
        free(lv[i]);
        sf_frame_free(&qf[i]);
    }
    free(qf);
    free(lv);
    free(seq);
    free(tree);
    free(t0s);
    free(hit);
    free(front);
    return maxd;
}

static int ncams(const int dims[3], const sf_kd *kd, camera *cams)
{
    int nc = 0;
    /* oblique parallel views, one per octant, with generic components */
    for (int s = 0; s < 8; s++) {
        camera *c = &cams[nc++];
        memset(c, 0, sizeof *c);
        c->dir[0] = (s & 1 ? -1 : 1) * 0.61;
        c->dir[1] = (s & 2 ? -1 : 1) * 0.37;
        c->dir[2] = (s & 4 ? -1 : 1) * 0.70;
        snprintf(c->name, sizeof c->name, "parallel octant %d", s);
    }
    for (int a = 0; a < 3; a++)
        for (int sg = 0; sg < 2; sg++) {
            camera *c = &cams[nc++];
            memset(c, 0, sizeof *c);
            c->dir[a] = sg ? -1 : 1;
            snprintf(c->name, sizeof c->name, "parallel axis %c%c", sg ? '-' : '+', "xyz"[a]);
        }
    double ctr[3] = {dims[0] / 2.0, dims[1] / 2.0, dims[2] / 2.0};
    double eyes[5][3] = {{-0.7 * dims[0], -0.4 * dims[1], -0.9 * dims[2]},
                         {1.8 * dims[0], 1.3 * dims[1], 0.4 * dims[2]},
                         {ctr[0] + 0.31, ctr[1] - 0.23, ctr[2] + 0.17},
                         {0.21 * dims[0], 0.77 * dims[1], 0.43 * dims[2]},
                         {0, 0, 0}};
    const char *what[5] = {"outside", "outside", "inside", "inside", "on the root's split plane"};
    memcpy(eyes[4], eyes[3], sizeof eyes[4]);
    if (kd->nchips > 0) {
        const sf_kd_node *r = &kd->node[kd->chip_node[0]];
        eyes[4][r->axis] = sf_kd_split_plane(kd, r, dims);
    }
    for (int e = 0; e < 5; e++)
        for (int look = 0; look < 2; look++) {
            camera *c = &cams[nc++];
            memset(c, 0, sizeof *c);
            c->persp = 1;
            memcpy(c->eye, eyes[e], sizeof c->eye);
            for (int k = 0; k < 3; k++) /* look at the centre, or away along an oblique axis */
                c->dir[k] = look ? (k == 0 ? -0.8 : 0.45) : ctr[k] - eyes[e][k] + 0.01 * (k + 1);
            snprintf(c->name, sizeof c->name, "eye %s, look %d", what[e], look);
        }
    return nc;
}

static void test_order(void)
{
    static const int OG[][3] = {{2, 1, 1}, {3, 1, 1}, {2, 2, 2}, {2, 3, 5}, {4, 4, 4}, {8, 4, 2}, {3, 2, 7}};
    int cases = 0, bad = 0, flips = 0, flips_seen = 0, root_flips = 0, root_seen = 0, fixed_bad = 0;
    double worst = 0, worst_fixed = 0;
    char first_bad[160] = "";
    for (size_t g = 0; g < sizeof OG / sizeof OG[0]; g++) {
        sf_kd kd;
        sf_kd_build(&kd, OG[g], NULL, NULL);
        int dims[3] = {OG[g][0] * 5 + 1, OG[g][1] * 4 + 3, OG[g][2] * 6 - 1}; /* uneven blocks */
        camera cams[32];
        int nc = ncams(dims, &kd, cams);
        int res = kd.nleaves > 30 ? 20 : 28;
        for (int ci = 0; ci < nc; ci++) {
            const camera *c = &cams[ci];
            double ferr = 0;
            double dd = order_case(&kd, dims, c, res, -1, 1000 + (uint64_t)ci * 31 + g, &ferr, 16);
            cases++;
            worst = fmax(worst, dd);
            /* fixed point vs exact: eT <= n/2 and eC <= n(1+depth)/2 LSB for n chips
             * (induction over the tree; docs/tree.md "Accuracy") */
            double bound = 0.5 * kd.nchips * (1 + kd.depth) + 0.5;
            worst_fixed = fmax(worst_fixed, ferr);
            fixed_bad += ferr > bound;
            if (dd > 1e-9) {
                if (!bad++)
                    snprintf(first_bad, sizeof first_bad, " first: %dx%dx%d %s diff %.3g", OG[g][0], OG[g][1],
                             OG[g][2], c->name, dd);
            }
            /* oblique parallel views cross every split plane with some ray: flipping any
             * chip must be seen; for the others count how often */
            for (int f = 0; f < kd.nchips; f++) {
                double fd = order_case(&kd, dims, c, res, f, 1000 + (uint64_t)ci * 31 + g, NULL, 16);
                flips++;
                flips_seen += fd > 1e-6;
                if (f == 0 && !c->persp && ci < 8) {
                    root_flips++;
                    root_seen += fd > 1e-6;
                }
                if (kd.nchips > 8 && f >= 3) /* big trees: a few chips per camera is enough */
                    f += kd.nchips / 6;
            }
        }
        sf_kd_free(&kd);
    }
    check(bad == 0, "tree order float", "%d grid x camera cases (8 oblique, 6 axis views; eyes outside, inside, on a "
          "split plane): double tree == sequential front-to-back along every ray, worst %.2g%s", cases, worst,
          first_bad);
    check(root_flips > 0 && root_seen == root_flips, "tree order wrong front bit is caught",
          "flipping the root's front bit breaks the order check in %d of %d oblique parallel cases (all chips: %d of "
          "%d flips seen)", root_seen, root_flips, flips_seen, flips);
    check(fixed_bad == 0, "tree order fixed-point error", "W=16 bit-exact tree vs the exact composite: worst %.2f LSB, "
          "within n(1+depth)/2 LSB on every case", worst_fixed);
}

/* ------------------------------------------------------------------ bit-exact model */

static void eval_rec(const sf_kd *kd, int k, const sf_frame *const *lv, size_t p, const unsigned char *front,
                     sf_mode mode, sf_chip_cfg cfg, uint32_t out[4])
{
    const sf_kd_node *n = &kd->node[k];
    if (n->leaf) {
        memcpy(out, lv[n->leaf_index]->px + p * 4, 4 * sizeof *out);
        return;
    }
    uint32_t a[4], b[4];
    eval_rec(kd, n->low, lv, p, front, mode, cfg, a);
    eval_rec(kd, n->high, lv, p, front, mode, cfg, b);
    int sat = 0;
    sf_chip_pixel(a, b, front[n->chip], mode, cfg, out, &sat);
}

/* Leaves in front-to-back order for the given front bits (in-order walk, children
 * swapped where b is in front). */
static void fb_order(const sf_kd *kd, int k, const unsigned char *front, int *ord, int *no)
{
    const sf_kd_node *n = &kd->node[k];
    if (n->leaf) {
        ord[(*no)++] = n->leaf_index;
        return;
    }
    int f = front[n->chip];
    fb_order(kd, f ? n->high : n->low, front, ord, no);
    fb_order(kd, f ? n->low : n->high, front, ord, no);
}

/* What the bit-exact model's grid x W x mode cases found. */
typedef struct {
    int cases, bad_rec, sat_bad;
    int zcases, zbad;                                 /* Z mode: pixels; not the nearest leaf */
    int assoc_bad;                                    /* volume mode: double lanes off sequential */
    int flips, flips_changed, flips8, flips8_changed; /* single-chip front-bit flips, W=16 and W=8 */
} model_tally;

/* Z mode: nearest Z wins, a tie goes to the frontmost leaf (ord: the n leaves fr
 * front to back). */
static void check_z_nearest(const sf_frame *fr, int n, const int *ord, const sf_frame *root, model_tally *t)
{
    size_t np = sf_frame_pixels(root);
    for (size_t p = 0; p < np; p++) {
        int best = ord[0];
        for (int i = 1; i < n; i++)
            if (fr[ord[i]].px[p * 4 + 3] < fr[best].px[p * 4 + 3])
                best = ord[i];
        t->zbad += memcmp(fr[best].px + p * 4, root->px + p * 4, 16) != 0;
        t->zcases++;
    }
}

/* Volume mode: the double tree equals sequential compositing in the same order
 * (ord: the n leaves fr, of np pixels, front to back). */
static void check_double_sequential(const sf_kd *kd, const sf_frame *fr, int n, const int *ord,
                                    const unsigned char *front, size_t np, model_tally *t)
{
    double **dl = malloc((size_t)n * sizeof *dl), *dt = malloc(np * 4 * sizeof *dt);
    for (int i = 0; i < n; i++) {
        dl[i] = malloc(np * 4 * sizeof **dl);
        sf_frame_to_double(&fr[i], dl[i]);
    }
    sf_tree_composite_ref(kd, (const double *const *)dl, np, front, SF_MODE_VOLUME, dt, NULL);
    for (size_t p = 0; p < np; p++) {
        double acc[4] = {0, 0, 0, 1}, o[4];
        for (int i = 0; i < n; i++) {
            sf_over_ref(acc, dl[ord[i]] + p * 4, o);
            memcpy(acc, o, sizeof acc);
        }
        for (int k = 0; k < 4; k++)
            t->assoc_bad += fabs(acc[k] - dt[p * 4 + k]) > 1e-12;
    }
    for (int i = 0; i < n; i++)
        free(dl[i]);
    free(dl);
    free(dt);
}

/* Volume mode: every chip's front bit matters. Random leaves make the front of a
 * big tree opaque, hiding what happens behind it, so this uses nearly transparent
 * leaves (T >= 15/16, written into fr) where every chip shows; *root is remade
 * from them. */
static void check_front_flips(const sf_kd *kd, sf_frame *fr, const sf_frame **lv, unsigned char *front,
                              sf_chip_cfg cfg, sf_frame *root, uint64_t *rs, model_tally *t)
{
    int n = kd->nleaves, w = cfg.w;
    size_t np = sf_frame_pixels(root);
    for (int i = 0; i < n; i++)
        for (size_t p = 0; p < np; p++) {
            uint32_t *q = fr[i].px + p * 4, mx = sf_max(w);
            q[3] = mx - sf_rand_below(rs, mx / 16 + 1);
            for (int k = 0; k < 3; k++)
                q[k] = sf_rand_below(rs, mx - q[3] + 1);
        }
    sf_frame_free(root);
    sf_tree_composite(kd, lv, front, SF_MODE_VOLUME, cfg, root, NULL, NULL, NULL);
    for (int c = 0; c < kd->nchips; c++) {
        front[c] ^= 1;
        sf_frame r2;
        sf_tree_composite(kd, lv, front, SF_MODE_VOLUME, cfg, &r2, NULL, NULL, NULL);
        int changed = memcmp(r2.px, root->px, np * 16) != 0;
        if (w == 16) { /* at W=8 a deep chip's effect can round away */
            t->flips++;
            t->flips_changed += changed;
        } else {
            t->flips8++;
            t->flips8_changed += changed;
        }
        sf_frame_free(&r2);
        front[c] ^= 1;
    }
}

/* One grid x W x mode case: random leaves and front bits through sf_tree_composite,
 * against the recursive evaluation and the mode's own checks. */
static void model_case(const int grid[3], int w, sf_mode mode, uint64_t *rs, model_tally *t)
{
    sf_kd kd;
    sf_kd_build(&kd, grid, NULL, NULL);
    int n = kd.nleaves;
    sf_frame *fr = calloc((size_t)n, sizeof *fr);
    const sf_frame **lv = malloc((size_t)n * sizeof *lv);
    for (int i = 0; i < n; i++) {
        sf_frame_random(&fr[i], 16, 8, w, mode, sf_rand_next(rs), kd.node[kd.leaf_node[i]].block, NULL);
        lv[i] = &fr[i];
    }
    unsigned char *front = calloc((size_t)n, 1), *csat = calloc((size_t)n, 1);
    for (int c = 0; c < kd.nchips; c++)
        front[c] = (unsigned char)sf_rand_below(rs, 2);
    sf_chip_cfg cfg = {w, 1};
    sf_frame root;
    int any = 0;
    sf_tree_composite(&kd, lv, front, mode, cfg, &root, csat, &any, NULL);
    t->sat_bad += any != 0; /* valid leaves never saturate */
    size_t np = sf_frame_pixels(&root);
    for (size_t p = 0; p < np; p++) {
        uint32_t e[4];
        eval_rec(&kd, 0, lv, p, front, mode, cfg, e);
        t->bad_rec += memcmp(e, root.px + p * 4, sizeof e) != 0;
    }
    t->cases++;
    int *ord = malloc((size_t)n * sizeof *ord), no = 0;
    fb_order(&kd, 0, front, ord, &no);
    if (mode == SF_MODE_Z) {
        check_z_nearest(fr, n, ord, &root, t);
    } else {
        check_double_sequential(&kd, fr, n, ord, front, np, t);
        check_front_flips(&kd, fr, lv, front, cfg, &root, rs, t);
    }
    free(ord);
    sf_frame_free(&root);
    for (int i = 0; i < n; i++)
        sf_frame_free(&fr[i]);
    free(fr);
    free(lv);
    free(front);
    free(csat);
    sf_kd_free(&kd);
}

/* Saturation: an invalid leaf in front (C = 1.0 with T = 1.0) over a non-zero C. */
static void model_saturation(void)
{
    sf_kd kd;
    int g3[3] = {3, 1, 1};
    sf_kd_build(&kd, g3, NULL, NULL);
    sf_frame f[3];
    const sf_frame *lv[3];
    for (int i = 0; i < 3; i++) {
        sf_frame_init(&f[i], 2, 1, 8, SF_MODE_VOLUME, NULL);
        lv[i] = &f[i];
    }
    uint32_t *p2 = sf_frame_pixel(&f[2], 1, 0), *p1 = sf_frame_pixel(&f[1], 1, 0);
    p2[0] = 255; /* leaf 2 violates the invariant */
    p1[0] = 10;
    unsigned char front[2] = {0, 1}, csat[2];
    sf_frame root;
    int any;
    sf_tree_composite(&kd, lv, front, SF_MODE_VOLUME, (sf_chip_cfg){8, 1}, &root, csat, &any, NULL);
    check(any && csat[1] && !csat[0] && root.px[4] == 255, "tree model saturation flag per chip",
          "invalid leaf 2 in front of leaf 1 sets chip 1's flag only (chip0 %d chip1 %d, R %u)", csat[0], csat[1],
          root.px[4]);
    sf_frame_free(&root);
    for (int i = 0; i < 3; i++)
        sf_frame_free(&f[i]);
    sf_kd_free(&kd);
}

/* sf_tree_fronts is the RTL's mux. */
static void model_front_mux(uint64_t *rs)
{
    sf_kd kd;
    int fb = 0, fn = 0;
    for (int g = 0; g < NGRIDS; g++) {
        sf_kd_build(&kd, GRIDS[g], NULL, NULL);
        unsigned char nf[64], fr1[64], fr2[64];
        for (int s = 0; s < 8; s++) {
            int sign[3] = {s & 1, (s >> 1) & 1, (s >> 2) & 1};
            double dir[3] = {sign[0] ? -1 : 1, sign[1] ? -1 : 1, sign[2] ? -1 : 1};
            for (int c = 0; c < kd.nchips; c++)
                nf[c] = (unsigned char)sf_rand_below(rs, 2);
            sf_tree_fronts(&kd, sign, 0, nf, fr1);
            sf_kd_fronts(&kd, NULL, dir, NULL, fr2);
            fb += memcmp(fr1, fr2, (size_t)kd.nchips) != 0;
            sf_tree_fronts(&kd, sign, 1, nf, fr1);
            fb += memcmp(fr1, nf, (size_t)kd.nchips) != 0;
            fn++;
        }
        sf_kd_free(&kd);
    }
    check(fb == 0, "tree model front mux", "%d cases: persp_en=0 gives view_sign[axis] (== sf_kd_fronts of the view), "
          "persp_en=1 gives node_front", fn);
}

static void test_model(void)
{
    int W_[2] = {8, 16};
    model_tally t = {0};
    uint64_t rs = 4242;
    for (int g = 0; g < NGRIDS; g++)
        for (int wi = 0; wi < 2; wi++)
            for (int mode = 0; mode < 2; mode++)
                model_case(GRIDS[g], W_[wi], (sf_mode)mode, &rs, &t);
    check(t.bad_rec == 0, "tree model bit-exact", "%d grid x W x mode cases: sf_tree_composite == independent recursive "
          "evaluation on every pixel (%d differ)", t.cases, t.bad_rec);
    check(t.flips > 0 && t.flips_changed == t.flips, "tree model wrong front bit changes the root",
          "W=16: %d of %d single-chip flips change the bit-exact root (W=8: %d of %d)", t.flips_changed, t.flips,
          t.flips8_changed, t.flips8);
    check(t.zbad == 0, "tree model Z nearest", "%d Z-mode pixels: root = nearest leaf, ties to the frontmost; %d differ",
          t.zcases, t.zbad);
    check(t.assoc_bad == 0, "tree model double == sequential", "double tree composite equals sequential compositing in "
          "the tree's front-to-back leaf order; %d lanes differ", t.assoc_bad);
    check(t.sat_bad == 0, "tree model no saturation on valid leaves", "%d cases with C <= 1-T leaves, %d saturated",
          t.cases, t.sat_bad);
    model_saturation();
    model_front_mux(&rs);
}

/* ------------------------------------------------------------------ culling */

static void test_cull(void)
{
    uint64_t rs = 777;
    int cases = 0, bad = 0, r0cases = 0, r0diff = 0;
    uint32_t r0max = 0;
    for (int g = 0; g < NGRIDS; g++)
        for (int r = 0; r < 4; r++) {
            int nb = GRIDS[g][0] * GRIDS[g][1] * GRIDS[g][2];
            unsigned char *keep = calloc((size_t)nb, 1);
            int kept = 0;
            for (int b = 0; b < nb; b++)
                kept += keep[b] = (unsigned char)(sf_rand_below(&rs, 2));
            if (!kept)
                keep[nb - 1] = 1;
            sf_kd full, cut;
            sf_kd_build(&full, GRIDS[g], NULL, NULL);
            sf_kd_build(&cut, GRIDS[g], keep, NULL);
            sf_frame *blk = calloc((size_t)nb, sizeof *blk);
            for (int b = 0; b < nb; b++) {
                if (keep[b])
                    sf_frame_random(&blk[b], 12, 6, 16, SF_MODE_VOLUME, sf_rand_next(&rs), b, NULL);
                else
                    sf_frame_init(&blk[b], 12, 6, 16, SF_MODE_VOLUME, NULL); /* identity: C=0, T=1 */
            }
            const sf_frame **lf = malloc((size_t)nb * sizeof *lf), **lc = malloc((size_t)nb * sizeof *lc);
            for (int i = 0; i < full.nleaves; i++)
                lf[i] = &blk[full.node[full.leaf_node[i]].block];
            for (int i = 0; i < cut.nleaves; i++)
                lc[i] = &blk[cut.node[cut.leaf_node[i]].block];
            int dims[3] = {8 * GRIDS[g][0], 8 * GRIDS[g][1], 8 * GRIDS[g][2]};
            double dir[3] = {(r & 1) ? -0.3 : 0.5, (r & 2) ? 0.2 : -0.7, 0.4};
            unsigned char *ff = calloc((size_t)nb, 1), *fc = calloc((size_t)nb, 1);
            sf_kd_fronts(&full, dims, dir, NULL, ff);
            sf_kd_fronts(&cut, dims, dir, NULL, fc);
            for (int round = 1; round >= 0; round--) {
                sf_frame a, b;
                sf_chip_cfg cfg = {16, round};
                sf_tree_composite(&full, lf, ff, SF_MODE_VOLUME, cfg, &a, NULL, NULL, NULL);
                sf_tree_composite(&cut, lc, fc, SF_MODE_VOLUME, cfg, &b, NULL, NULL, NULL);
                size_t nl = sf_frame_pixels(&a) * 4;
                int d = 0;
                for (size_t k = 0; k < nl; k++) {
                    uint32_t e = a.px[k] > b.px[k] ? a.px[k] - b.px[k] : b.px[k] - a.px[k];
                    d += e != 0;
                    if (!round && e > r0max)
                        r0max = e;
                }
                if (round) {
                    bad += d != 0;
                    cases++;
                } else {
                    r0diff += d != 0;
                    r0cases++;
                }
                sf_frame_free(&a);
                sf_frame_free(&b);
            }
            for (int b = 0; b < nb; b++)
                sf_frame_free(&blk[b]);
            free(blk);
            free(lf);
            free(lc);
            free(ff);
            free(fc);
            free(keep);
            sf_kd_free(&full);
            sf_kd_free(&cut);
        }
    check(bad == 0, "tree cull lossless", "%d random keep-masks, ROUND=1: culled tree == full tree with identity "
          "leaves, bit for bit (%d differ)", cases, bad);
    printf("INFO tree cull ROUND=0: %d of %d cases differ, by at most %u LSB (T=1.0 is no identity when truncating)\n",
           r0diff, r0cases, (unsigned)r0max);
}

/* ------------------------------------------------------------------ streams */

static void test_stream(void)
{
    int bad = 0, n = 0;
    for (int w = SF_W_MIN; w <= SF_W_MAX; w++)
        for (int mode = 0; mode < 2; mode++) {
            sf_frame f, g;
            sf_frame_random(&f, 7, 3, w, (sf_mode)mode, (uint64_t)w * 3 + (uint64_t)mode, 5, NULL);
            f.lo[0] = 1;
            f.hi[2] = 9;
            size_t sz = sf_stream_size(&f);
            unsigned char *buf = malloc(sz);
            sf_err err;
            int rc = sf_stream_encode(&f, buf, sz, &err) || sf_stream_decode("mem", buf, sz, &g, &err);
            bad += rc || g.width != 7 || g.height != 3 || g.w != w || g.mode != (sf_mode)mode || g.block != 5 ||
                   g.lo[0] != 1 || g.hi[2] != 9 || memcmp(f.px, g.px, 21 * 16) != 0;
            /* a lane one above the maximum must be refused */
            buf[SF_STREAM_HEADER + (size_t)((w + 7) / 8) * 4 * 2] = 0xff;
            for (int b = 1; b < (w + 7) / 8; b++)
                buf[SF_STREAM_HEADER + (size_t)((w + 7) / 8) * 4 * 2 + b] = 0xff;
            sf_frame h;
            int over = (w % 8) != 0; /* only then does an all-ones field exceed 2^W-1 */
            int rc2 = sf_stream_decode("mem", buf, sz, &h, &err);
            bad += over ? rc2 == 0 : rc2 != 0;
            if (!rc2)
                sf_frame_free(&h);
            if (!rc)
                sf_frame_free(&g);
            sf_frame_free(&f);
            free(buf);
            n++;
        }
    check(bad == 0, "tree stream round trip", "%d (W, mode) pairs encode and decode losslessly, lanes above 2^W-1 are "
          "refused; %d problems", n, bad);
}

int main(void)
{
    test_shape();
    test_order();
    test_model();
    test_cull();
    test_stream();
    return check_exit();
}
