/* fcomposite.c — the float reference composite of block semiframes over the k-d
 * tree (sf_fframe_composite): the same tree and front bits as the chips, the
 * double-precision operator sf_over_ref, or the Z-min rule in Z mode. It is what
 * the decomposition test compares with the single-block render. */
#include <stdlib.h>
#include <string.h>

#include "sf_render.h"

/* Frame of node n: a leaf's own frame, or a new frame (*owned = 1) for a chip. */
static int node_frame(const sf_kd *kd, const unsigned char *front, sf_fframe *const *leaves, int n, sf_fframe **res,
                      int *owned, sf_err *err)
{
    const sf_kd_node *nd = &kd->node[n];
    if (nd->leaf) {
        *res = leaves[nd->leaf_index];
        *owned = 0;
        return 0;
    }
    sf_fframe *a, *b;
    int oa, ob;
    if (node_frame(kd, front, leaves, nd->low, &a, &oa, err))
        return -1;
    if (node_frame(kd, front, leaves, nd->high, &b, &ob, err)) {
        if (oa) {
            sf_fframe_free(a);
            free(a);
        }
        return -1;
    }
    int rc = 0;
    sf_fframe *out = calloc(1, sizeof *out);
    if (!out || a->width != b->width || a->height != b->height || a->mode != b->mode) {
        rc = sf_err_set(err, "composite: chip %d: children differ in size or mode, or out of memory", nd->chip);
    } else if (sf_fframe_init(out, a->width, a->height, a->mode, err)) {
        rc = -1;
    } else {
        int bf = front[nd->chip];
        const sf_fframe *f = bf ? b : a, *k = bf ? a : b;
        size_t np = (size_t)a->width * (size_t)a->height;
        for (size_t i = 0; i < np; i++) {
            const double *pf = f->px + i * SF_LANES, *pk = k->px + i * SF_LANES;
            double *po = out->px + i * SF_LANES;
            if (a->mode == SF_MODE_Z)
                memcpy(po, pk[SF_LANE_Z] < pf[SF_LANE_Z] ? pk : pf, SF_LANES * sizeof *po);
            else
                sf_over_ref(pf, pk, po);
        }
    }
    if (oa) {
        sf_fframe_free(a);
        free(a);
    }
    if (ob) {
        sf_fframe_free(b);
        free(b);
    }
    if (rc) {
        free(out);
        return -1;
    }
    *res = out;
    *owned = 1;
    return 0;
}

int sf_fframe_composite(const sf_kd *kd, const unsigned char *front, sf_fframe *const *leaves, sf_fframe *out,
                        sf_err *err)
{
    sf_fframe *r;
    int owned;
    memset(out, 0, sizeof *out);
    if (node_frame(kd, front, leaves, 0, &r, &owned, err))
        return -1;
    if (owned) {
        *out = *r;
        free(r);
    } else if (sf_fframe_init(out, r->width, r->height, r->mode, err)) {
        return -1;
    } else {
        memcpy(out->px, r->px, (size_t)r->width * (size_t)r->height * SF_LANES * sizeof *out->px);
    }
    out->block = -1;
    memset(out->lo, 0, sizeof out->lo);
    memset(out->hi, 0, sizeof out->hi);
    out->rect[0] = out->rect[1] = 0;
    out->rect[2] = out->width;
    out->rect[3] = out->height;
    return 0;
}

int sf_fframe_background(const sf_fframe *root, const double bg[3], sf_fframe *out, sf_err *err)
{
    for (int c = 0; c < 3; c++)
        if (!(bg[c] >= 0.0 && bg[c] <= 1.0))
            return sf_err_set(err, "background colour %g %g %g: components must be in [0,1]", bg[0], bg[1], bg[2]);
    if (sf_fframe_init(out, root->width, root->height, root->mode, err))
        return -1;
    double b[SF_LANES] = {bg[0], bg[1], bg[2], root->mode == SF_MODE_Z ? 1.0 : 0.0};
    size_t n = (size_t)root->width * (size_t)root->height;
    for (size_t i = 0; i < n; i++) {
        const double *p = root->px + i * SF_LANES;
        double *o = out->px + i * SF_LANES;
        if (root->mode == SF_MODE_Z) {
            const double *src = p[SF_LANE_Z] < b[SF_LANE_Z] ? p : b;
            memcpy(o, src, SF_LANES * sizeof *o);
        } else {
            sf_over_ref(p, b, o);
        }
    }
    return 0;
}
