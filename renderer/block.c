/* block.c — a block's private copy of its voxels plus ghost layers, and the
 * per-brick value ranges that let the ray caster skip empty space.
 *
 * This is what makes the object-space subdivision honest: the ray caster samples a
 * block only through this copy, never through the whole volume, exactly as an ICE
 * processor holding only its block of data would.
 */
#include <float.h>
#include <stdlib.h>
#include <string.h>

#include "render_internal.h"

void sf_block_data_free(sf_block_data *b)
{
    if (!b)
        return;
    free(b->vox);
    for (int a = 0; a < 3; a++)
        free(b->off[a]);
    free(b->bempty);
    for (int a = 0; a < 3; a++)
        free(b->bix[a]);
    free(b->bdist);
    for (int a = 0; a < 3; a++)
        free(b->cell[a]);
    free(b->bx);
    free(b->by);
    free(b->bz);
    if (b->sval != b->svox)
        free(b->sval);
    free(b->svox);
    free(b->sbrick);
    free(b);
}

/* Precision single: the copy in bricks of the skipping bricks' cells, each with the
 * voxel layer after it (render_internal.h), made from the copy (the same values and
 * gradients). A brick is stored when a sample may read it: every brick with
 * skipping off, the non-empty ones with it on (a lane in an empty brick reads a
 * live lane's cell). A voxel of a stored brick past the volume's edge or the
 * copy's gets the nearest one inside (the edge's value is the clamp of i1; past the
 * copy nothing is read). */
int sf_block_single_make(const sf_renderer *r, sf_block_data *b)
{
    const int B = b->bsize, vs = b->vstride;
    int E[3];
    for (int a = 0; a < 3; a++) /* a brick larger than the block is stored as large as the block */
        E[a] = b->sedge[a];
    size_t nb = (size_t)b->bdims[0] * (size_t)b->bdims[1] * (size_t)b->bdims[2], nstored = 0;
    const size_t bfloats = (size_t)E[0] * (size_t)E[1] * (size_t)E[2] * (size_t)vs;
    b->sbrick = malloc(nb * sizeof *b->sbrick);
    if (!b->sbrick)
        return -1;
    for (size_t i = 0; i < nb; i++) {
        int keep = !r->o.empty_skip || !b->bempty[i];
        b->sbrick[i] = keep ? (ptrdiff_t)(nstored++ * bfloats) : -1;
    }
    b->svox = malloc((nstored ? nstored : 1) * bfloats * sizeof *b->svox);
    if (!b->svox)
        return -1;
    b->sval = b->svox;
    if (vs > 1) { /* with gradients, the values once more on their own */
        b->sval = malloc((nstored ? nstored : 1) * (bfloats / (size_t)vs) * sizeof *b->sval);
        if (!b->sval)
            return -1;
    }
    for (int bz = 0; bz < b->bdims[2]; bz++)
        for (int by = 0; by < b->bdims[1]; by++)
            for (int bx = 0; bx < b->bdims[0]; bx++) {
                size_t id = (size_t)bx + (size_t)b->bdims[0] * ((size_t)by + (size_t)b->bdims[1] * (size_t)bz);
                if (b->sbrick[id] < 0)
                    continue;
                float *dst = b->svox + b->sbrick[id], *dval = b->sval + b->sbrick[id] / vs;
                int bi[3] = {bx, by, bz};
                ptrdiff_t src[3][1025];
                for (int a = 0; a < 3; a++)
                    for (int q = 0; q < E[a]; q++) {
                        int g = b->lo[a] + bi[a] * B + q, top = b->clo[a] + b->cdims[a] - 1;
                        top = top < r->dims[a] - 1 ? top : r->dims[a] - 1;
                        g = g < top ? g : top;
                        src[a][q] = b->off[a][g - b->clo[a]];
                    }
                for (int z = 0; z < E[2]; z++)
                    for (int y = 0; y < E[1]; y++)
                        for (int x = 0; x < E[0]; x++) {
                            const float *s = b->vox + src[0][x] + src[1][y] + src[2][z];
                            memcpy(dst, s, (size_t)vs * sizeof *dst);
                            dst += vs;
                            if (vs > 1)
                                *dval++ = s[0];
                        }
            }
    return 0;
}

/* Central differences (paper eq. 3) at every voxel of the copy, world units:
 * (v[i+1] - v[i-1]) / (d h), both neighbours clamped to the VOLUME and d their true
 * distance (one-sided at an edge; zero along a one-voxel axis), so the result is
 * the same in every block. The copy's outermost ghost layer lacks a neighbour that
 * lies in the volume but outside the copy; those voxels get a one-sided value that
 * no sample ever reads (samples read gradients at the corners of cells inside the
 * block, and the ghosts reach one voxel further). */
typedef struct grad_tabs {
    ptrdiff_t *nlo[3], *nhi[3]; /* per axis and copy index: offsets of the two neighbours */
    double *ninv[3];            /* and 1/(d h) */
} grad_tabs;

static void grad_tabs_free(grad_tabs *t)
{
    for (int a = 0; a < 3; a++) {
        free(t->nlo[a]);
        free(t->nhi[a]);
        free(t->ninv[a]);
    }
}

static int grad_tabs_make(const sf_renderer *r, const sf_block_data *b, grad_tabs *t)
{
    int ok = 1;
    memset(t, 0, sizeof *t);
    for (int a = 0; a < 3; a++) {
        t->nlo[a] = malloc((size_t)b->cdims[a] * sizeof *t->nlo[a]);
        t->nhi[a] = malloc((size_t)b->cdims[a] * sizeof *t->nhi[a]);
        t->ninv[a] = malloc((size_t)b->cdims[a] * sizeof *t->ninv[a]);
        ok = ok && t->nlo[a] && t->nhi[a] && t->ninv[a];
        for (int i = 0; ok && i < b->cdims[a]; i++) {
            int g = b->clo[a] + i, n1 = r->dims[a] - 1;
            int glo = g > 0 ? g - 1 : 0, ghi = g < n1 ? g + 1 : n1;
            int cl = glo - b->clo[a], ch = ghi - b->clo[a];
            cl = cl < 0 ? 0 : cl;
            ch = ch > b->cdims[a] - 1 ? b->cdims[a] - 1 : ch;
            t->nlo[a][i] = b->off[a][cl];
            t->nhi[a][i] = b->off[a][ch];
            t->ninv[a][i] = r->inv_sp[a][ghi - glo]; /* the true distance, from the volume's clamp */
        }
    }
    if (!ok)
        grad_tabs_free(t);
    return ok ? 0 : -1;
}

/* Gradients of the copy's voxels in the local box [q0, q1] (inclusive). */
static void make_gradients(sf_block_data *b, const grad_tabs *t, const int q0[3], const int q1[3])
{
    const float *v = b->vox;
    for (int z = q0[2]; z <= q1[2]; z++)
        for (int y = q0[1]; y <= q1[1]; y++) {
            ptrdiff_t oy = b->off[1][y], oz = b->off[2][z];
            ptrdiff_t yl = t->nlo[1][y] + oz, yh = t->nhi[1][y] + oz, zl = t->nlo[2][z] + oy, zh = t->nhi[2][z] + oy;
            double iy = t->ninv[1][y], iz = t->ninv[2][z];
            for (int x = q0[0]; x <= q1[0]; x++) {
                ptrdiff_t ox = b->off[0][x];
                float *dst = b->vox + ox + oy + oz;
                dst[1] = (float)(((double)v[t->nhi[0][x] + oy + oz] - (double)v[t->nlo[0][x] + oy + oz]) *
                                 t->ninv[0][x]);
                dst[2] = (float)(((double)v[ox + yh] - (double)v[ox + yl]) * iy);
                dst[3] = (float)(((double)v[ox + zh] - (double)v[ox + zl]) * iz);
            }
        }
}

/* Chebyshev (L-infinity) distance transform of the brick grid: bdist = distance
 * in bricks to the nearest non-empty brick, capped at 255. Separable: the 1-D
 * distance along x, then d2 = min over y' of max(|y - y'|, d1(y')), then the same
 * along z (O(n^2) per line; a block has at most a few thousand bricks a side^2). */
static int brick_distance(sf_block_data *b)
{
    int nx = b->bdims[0], ny = b->bdims[1], nz = b->bdims[2];
    size_t n = (size_t)nx * ny * nz;
    int *d = malloc(n * sizeof *d), *e = malloc(n * sizeof *e);
    if (!d || !e) {
        free(d);
        free(e);
        return -1;
    }
    const int INF = 1 << 20;
#define BI(x, y, z) ((size_t)(x) + (size_t)nx * ((size_t)(y) + (size_t)ny * (size_t)(z)))
    for (int z = 0; z < nz; z++)
        for (int y = 0; y < ny; y++)
            for (int x = 0; x < nx; x++) {
                int best = INF;
                for (int x2 = 0; x2 < nx; x2++)
                    if (!b->bempty[BI(x2, y, z)]) {
                        int dd = x > x2 ? x - x2 : x2 - x;
                        best = dd < best ? dd : best;
                    }
                d[BI(x, y, z)] = best;
            }
    for (int z = 0; z < nz; z++)
        for (int x = 0; x < nx; x++)
            for (int y = 0; y < ny; y++) {
                int best = INF;
                for (int y2 = 0; y2 < ny; y2++) {
                    int dd = y > y2 ? y - y2 : y2 - y, v = d[BI(x, y2, z)];
                    int m = dd > v ? dd : v;
                    best = m < best ? m : best;
                }
                e[BI(x, y, z)] = best;
            }
    for (int y = 0; y < ny; y++)
        for (int x = 0; x < nx; x++)
            for (int z = 0; z < nz; z++) {
                int best = INF;
                for (int z2 = 0; z2 < nz; z2++) {
                    int dd = z > z2 ? z - z2 : z2 - z, v = e[BI(x, y, z2)];
                    int m = dd > v ? dd : v;
                    best = m < best ? m : best;
                }
                b->bdist[BI(x, y, z)] = (unsigned char)(best > 255 ? 255 : best);
            }
#undef BI
    free(d);
    free(e);
    return 0;
}

/* The block's box, its bounds as doubles and the box of its copy (the box with its
 * ghosts, clipped to the volume); *n: the copy's voxel count. Fails when the volume
 * handed in does not hold the copy. */
static int block_box(const sf_renderer *r, int block, sf_block_data *b, size_t *n, sf_err *err)
{
    const sf_volume *v = r->vol;
    sf_kd_block_box(r->o.grid, r->dims, block, b->lo, b->hi);
    b->nonempty_box = 1;
    *n = 1;
    for (int a = 0; a < 3; a++) {
        int N = r->dims[a];
        b->shi[a] = b->hi[a] < N - 1 ? b->hi[a] : N - 1;
        b->dlo[a] = (double)b->lo[a];
        b->dhi[a] = (double)b->hi[a];
        b->dtop[a] = (double)(N - 1);
        if (b->hi[a] <= b->lo[a])
            b->nonempty_box = 0;
        int c0 = b->lo[a] - r->ghost_lo[a], c1 = b->hi[a] + r->ghost_hi[a]; /* [c0, c1) */
        c0 = c0 < 0 ? 0 : c0;
        c1 = c1 > N ? N : c1;
        if (c1 <= c0) { /* an empty box (more blocks than voxels) still gets one voxel */
            c0 = c0 < N - 1 ? c0 : N - 1;
            c1 = c0 + 1;
        }
        b->clo[a] = c0;
        b->cdims[a] = c1 - c0;
        /* The volume handed in may itself be a sub-box; it must hold the copy. */
        if (c0 < v->lo[a] || c1 > v->lo[a] + v->dims[a])
            return sf_err_set(err, "%s: block %d needs voxels [%d,%d) along %c but the volume holds [%d,%d)",
                              v->name, block, c0, c1, "xyz"[a], v->lo[a], v->lo[a] + v->dims[a]);
        *n *= (size_t)b->cdims[a];
    }
    return 0;
}

/* The copy of the block's n voxels in the bricked layout through per-axis offset
 * tables (render_internal.h). */
static int block_copy(const sf_renderer *r, int block, sf_block_data *b, size_t n, sf_err *err)
{
    const sf_volume *v = r->vol;
    const int VB = SF_VOX_BRICK;
    int nvb[3];
    for (int a = 0; a < 3; a++)
        nvb[a] = (b->cdims[a] + VB - 1) / VB;
    size_t nalloc = (size_t)nvb[0] * nvb[1] * nvb[2] * VB * VB * VB;
    /* With gradients each voxel holds (value, gx, gy, gz): the central differences
     * are computed once here instead of 48 loads per sample. */
    ptrdiff_t vs = r->need_grad ? 4 : 1;
    b->vstride = (int)vs;
    nalloc *= (size_t)vs;
    ptrdiff_t bstride[3] = {vs * VB * VB * VB, vs * VB * VB * VB * nvb[0], vs * VB * VB * VB * nvb[0] * nvb[1]};
    ptrdiff_t lstride[3] = {vs, vs * VB, vs * VB * VB};
    for (int a = 0; a < 3; a++) {
        b->off[a] = malloc((size_t)b->cdims[a] * sizeof *b->off[a]);
        if (!b->off[a])
            return sf_err_set(err, "block %d: out of memory", block);
        for (int i = 0; i < b->cdims[a]; i++)
            b->off[a][i] = (i / VB) * bstride[a] + (i % VB) * lstride[a];
    }
    b->vox = calloc(nalloc, sizeof *b->vox);
    if (!b->vox)
        return sf_err_set(err, "block %d: out of memory for %zu voxels", block, n);
    for (int z = 0; z < b->cdims[2]; z++)
        for (int y = 0; y < b->cdims[1]; y++) {
            const float *src = v->data + (size_t)(b->clo[0] - v->lo[0]) +
                               (size_t)v->dims[0] * ((size_t)(b->clo[1] + y - v->lo[1]) +
                                                     (size_t)v->dims[1] * (size_t)(b->clo[2] + z - v->lo[2]));
            float *dst = b->vox + b->off[1][y] + b->off[2][z];
            for (int x = 0; x < b->cdims[0]; x++)
                dst[b->off[0][x]] = src[x];
        }
    return 0;
}

/* Bricks of the block's cells: a sample p with floor(p) in brick cells [c0, c1)
 * reads voxels c0 .. c1 (the +1 of trilinear and of nearest rounding up, clipped
 * at the volume edge), so that is the range a brick must be judged on. Their
 * counts, the per-axis brick tables, the cells' entries and the (unset) emptiness
 * and distance arrays; *nb: the brick count. */
static int block_bricks(const sf_renderer *r, int block, sf_block_data *b, size_t *nb, sf_err *err)
{
    int B = r->o.brick;
    b->bsize = B;
    *nb = 1;
    for (int a = 0; a < 3; a++) {
        int cells = b->hi[a] - b->lo[a];
        b->bdims[a] = cells > 0 ? (cells + B - 1) / B : 1;
        *nb *= (size_t)b->bdims[a];
    }
    b->bempty = malloc(*nb);
    for (int a = 0; a < 3; a++) { /* precision single's stored brick edge (voxels) */
        int cells = b->hi[a] - b->lo[a] > 0 ? b->hi[a] - b->lo[a] : 1;
        b->sedge[a] = (B < cells ? B : cells) + 1;
    }
    int *tab[3];
    for (int a = 0; a < 3; a++) {
        int cells = b->hi[a] - b->lo[a] > 0 ? b->hi[a] - b->lo[a] : 1;
        tab[a] = malloc((size_t)cells * sizeof *tab[a]);
        int mulb = a == 0 ? 1 : a == 1 ? b->bdims[0] : b->bdims[0] * b->bdims[1];
        b->bix[a] = malloc((size_t)cells * sizeof *b->bix[a]);
        for (int c = 0; tab[a] && b->bix[a] && c < cells; c++) {
            tab[a][c] = (c / B) * mulb;
            b->bix[a][c] = c / B;
        }
    }
    b->bx = tab[0];
    b->by = tab[1];
    b->bz = tab[2];
    int cells_ok = 1;
    for (int a = 0; a < 3; a++) {
        b->cell[a] = calloc((size_t)b->cdims[a], sizeof *b->cell[a]);
        cells_ok = cells_ok && b->cell[a] && tab[a];
        for (int i = 0; cells_ok && i < b->cdims[a]; i++) {
            int g = b->clo[a] + i, n1 = r->dims[a] - 1, g1 = g < n1 ? g + 1 : n1;
            sf_cell_ent *e = &b->cell[a][i];
            e->o0 = b->off[a][i];
            /* (an i1 past the copy is never read) */
            e->d1 = g1 - b->clo[a] < b->cdims[a] ? (int)(b->off[a][g1 - b->clo[a]] - e->o0) : 0;
            e->brick = g >= b->lo[a] && g < b->hi[a] ? tab[a][g - b->lo[a]] : 0;
        }
    }
    b->bdist = malloc(*nb);
    if (!cells_ok || !b->bempty || !b->bdist || !b->bx || !b->by || !b->bz || !b->bix[0] || !b->bix[1] || !b->bix[2])
        return sf_err_set(err, "block %d: out of memory for %zu bricks", block, *nb);
    return 0;
}

/* Each brick's value range over the voxels its cells read: whether it is empty, the
 * block's range (fmin, fmax), and the gradients of the non-empty bricks. */
static void block_judge_bricks(const sf_renderer *r, sf_block_data *b, const grad_tabs *gt)
{
    const int B = b->bsize;
    b->fmin = DBL_MAX;
    b->fmax = -DBL_MAX;
    for (int bz = 0; bz < b->bdims[2]; bz++)
        for (int by = 0; by < b->bdims[1]; by++)
            for (int bx = 0; bx < b->bdims[0]; bx++) {
                int bi[3] = {bx, by, bz}, v0[3], v1[3];
                for (int a = 0; a < 3; a++) {
                    int c0 = b->lo[a] + bi[a] * B, c1 = c0 + B < b->hi[a] ? c0 + B : b->hi[a];
                    v0[a] = c0;
                    v1[a] = c1 < r->dims[a] - 1 ? c1 : r->dims[a] - 1; /* inclusive */
                    if (v1[a] < v0[a])
                        v1[a] = v0[a] < r->dims[a] ? v0[a] : r->dims[a] - 1;
                    v0[a] -= b->clo[a];
                    v1[a] -= b->clo[a];
                }
                float mn = FLT_MAX, mx = -FLT_MAX;
                for (int z = v0[2]; z <= v1[2]; z++)
                    for (int y = v0[1]; y <= v1[1]; y++) {
                        const float *row = b->vox + b->off[1][y] + b->off[2][z];
                        for (int x = v0[0]; x <= v1[0]; x++) {
                            float val = row[b->off[0][x]];
                            mn = val < mn ? val : mn;
                            mx = val > mx ? val : mx;
                        }
                    }
                int be = r->single ? sf_tf_lut_range_empty_single(&r->lut, mn, mx)
                                   : sf_tf_lut_range_empty(&r->lut, mn, mx);
                b->bempty[(size_t)bx + (size_t)b->bdims[0] * ((size_t)by + (size_t)b->bdims[1] * (size_t)bz)] =
                    (unsigned char)be;
                /* Gradients are read only where the opacity is not zero, i.e. at the
                 * corners of cells in non-empty bricks (volume mode): compute just
                 * those (the rest stay 0 and are never read). */
                if (r->need_grad && !be && r->o.mode == SF_MODE_VOLUME)
                    make_gradients(b, gt, v0, v1);
                if (mn < b->fmin)
                    b->fmin = mn;
                if (mx > b->fmax)
                    b->fmax = mx;
            }
}

/* Whether the whole block is empty: an empty box; in Z mode no crossing of the
 * isovalue in the copy; in volume mode a transparent value range. */
static void block_judge(const sf_renderer *r, sf_block_data *b)
{
    if (!b->nonempty_box) {
        b->empty = 1;
    } else if (r->o.mode == SF_MODE_Z) {
        /* A crossing needs values on both sides of the isovalue somewhere in the
         * copy (which holds the sample before the block too). */
        float mn = FLT_MAX, mx = -FLT_MAX;
        for (int z = 0; z < b->cdims[2]; z++)
            for (int y = 0; y < b->cdims[1]; y++)
                for (int x = 0; x < b->cdims[0]; x++) {
                    float val = b->vox[b->off[0][x] + b->off[1][y] + b->off[2][z]];
                    mn = val < mn ? val : mn;
                    mx = val > mx ? val : mx;
                }
        b->empty = !(mn < r->o.isovalue && mx >= r->o.isovalue);
    } else {
        b->empty = r->single ? sf_tf_lut_range_empty_single(&r->lut, (float)b->fmin, (float)b->fmax)
                             : sf_tf_lut_range_empty(&r->lut, b->fmin, b->fmax);
    }
}

static int make(const sf_renderer *r, int block, sf_block_data **out, sf_err *err)
{
    sf_block_data *b = calloc(1, sizeof *b);
    if (!b)
        return sf_err_set(err, "block %d: out of memory", block);
    b->block = block;
    size_t n, nb;
    int rc;
    if ((rc = block_box(r, block, b, &n, err)) || (rc = block_copy(r, block, b, n, err)) ||
        (rc = block_bricks(r, block, b, &nb, err))) {
        sf_block_data_free(b);
        return rc;
    }
    grad_tabs gt;
    memset(&gt, 0, sizeof gt);
    if (r->need_grad && grad_tabs_make(r, b, &gt)) {
        sf_block_data_free(b);
        return sf_err_set(err, "block %d: out of memory for gradients", block);
    }
    block_judge_bricks(r, b, &gt);
    if (brick_distance(b)) {
        grad_tabs_free(&gt);
        sf_block_data_free(b);
        return sf_err_set(err, "block %d: out of memory for %zu bricks", block, nb);
    }
    if (r->need_grad && r->o.mode == SF_MODE_Z) {
        /* The isosurface reads gradients wherever it hits, also between the block
         * and the sample before it, in the ghosts. */
        int q0[3] = {0, 0, 0}, q1[3] = {b->cdims[0] - 1, b->cdims[1] - 1, b->cdims[2] - 1};
        make_gradients(b, &gt, q0, q1);
    }
    grad_tabs_free(&gt);
    if (r->single && b->nonempty_box && sf_block_single_make(r, b)) {
        sf_block_data_free(b);
        return sf_err_set(err, "block %d: out of memory for the single-precision copy", block);
    }
    block_judge(r, b);
    *out = b;
    return 0;
}

int sf_block_data_get(sf_renderer *r, int block, sf_block_data **out, sf_err *err)
{
    if (block < 0 || block >= r->nblocks)
        return sf_err_set(err, "block %d: no such block (grid has %d)", block, r->nblocks);
    pthread_mutex_lock(&r->lock);
    sf_block_data *b = r->bd[block];
    pthread_mutex_unlock(&r->lock);
    if (b) {
        *out = b;
        return 0;
    }
    /* Build outside the lock (copies can be large); a racing builder's copy is
     * identical, so the loser just frees its own. */
    if (make(r, block, &b, err))
        return -1;
    pthread_mutex_lock(&r->lock);
    if (r->bd[block]) {
        sf_block_data_free(b);
        b = r->bd[block];
    } else {
        r->bd[block] = b;
    }
    pthread_mutex_unlock(&r->lock);
    *out = b;
    return 0;
}
