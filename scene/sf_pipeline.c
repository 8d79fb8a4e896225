/* sf_pipeline.c — from a scene to block semiframes, keep-mask and front bits
 * (see sf_pipeline.h). The only place a scene's keys are turned into renderer
 * options, so `semiframe render` and `semiframe sim` render identically. */
#include "sf_pipeline.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sf_clock.h"
#include "sf_metrics.h"
#include "sf_synth.h"
#include "sf_tree.h"

static int load_volume(const sf_scene *s, sf_volume *v, sf_err *err)
{
    if (s->synth != SF_SCENE_SYNTH_NONE) {
        sf_synth_kind k = SF_SYNTH_ML;
        switch (s->synth) {
        case SF_SCENE_SYNTH_ML: k = SF_SYNTH_ML; break;
        case SF_SCENE_SYNTH_SHEPP: k = SF_SYNTH_SHEPP_LOGAN; break;
        case SF_SCENE_SYNTH_SHELLS: k = SF_SYNTH_SHELLS; break;
        case SF_SCENE_SYNTH_RAMP: k = SF_SYNTH_RAMP; break;
        case SF_SCENE_SYNTH_NONE: break;
        }
        sf_synth syn;
        sf_synth_defaults(&syn, k);
        if (sf_synth_make(&syn, s->size, v, err))
            return -1;
    } else if (s->raw) {
        static const sf_voxel_type types[] = {SF_VOX_U8, SF_VOX_U16, SF_VOX_I16, SF_VOX_F32};
        double sp[3] = {1, 1, 1};
        if (sf_volume_load_raw(s->file, s->raw_dims, types[s->raw_type], s->raw_big_endian, sp, v, err))
            return -1;
    } else if (sf_volume_load(s->file, v, err)) {
        return -1;
    }
    if (s->spacing[0] > 0)
        memcpy(v->spacing, s->spacing, sizeof v->spacing);
    for (int a = 0; a < 3; a++)
        if (s->grid[a] > v->dims[a])
            return sf_err_set(err, "%s: block grid %dx%dx%d has more blocks than the volume's %d voxels along %c",
                              s->source, s->grid[0], s->grid[1], s->grid[2], v->dims[a], "xyz"[a]);
    return 0;
}

static void cross(const double a[3], const double b[3], double o[3])
{
    o[0] = a[1] * b[2] - a[2] * b[1];
    o[1] = a[2] * b[0] - a[0] * b[2];
    o[2] = a[0] * b[1] - a[1] * b[0];
}

static void normalize(double v[3])
{
    double n = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    if (n > 0)
        for (int a = 0; a < 3; a++)
            v[a] /= n;
}

/* The scene's orbit camera: azimuth 0 puts the eye on the -y side, positive
 * azimuth turns it counter-clockwise seen from +z, elevation raises it. */
static int make_camera(const sf_scene *s, const sf_volume *v, sf_camera *cam, sf_err *err)
{
    const double d2r = acos(-1.0) / 180.0;
    double az = s->azimuth * d2r, el = s->elevation * d2r;
    double dir[3] = {sin(az) * cos(el), -cos(az) * cos(el), sin(el)};
    sf_camera_fit(v->dims, v->spacing, dir, s->up, s->proj == SF_SCENE_PERSPECTIVE, cam);
    if (s->proj == SF_SCENE_PARALLEL) {
        cam->view_height /= s->zoom;
    } else {
        double diag2 = 0;
        for (int a = 0; a < 3; a++) {
            double e = (v->dims[a] - 1) * v->spacing[a];
            diag2 += e * e;
        }
        double dist = s->distance * sqrt(diag2);
        for (int a = 0; a < 3; a++)
            cam->eye[a] = cam->target[a] + dir[a] * dist;
        cam->fov_y = 2.0 * atan(tan(s->fov * d2r / 2.0) / s->zoom) / d2r;
    }
    if (sf_camera_check(cam, err)) {
        char m[sizeof err->msg];
        snprintf(m, sizeof m, "%s", err ? err->msg : "");
        return sf_err_set(err, "%s: [camera]: %s", s->source, m);
    }
    return 0;
}

static void make_opts(const sf_scene *s, const sf_volume *v, const sf_camera *cam, sf_render_opts *o)
{
    sf_render_opts_default(o);
    o->width = s->width;
    o->height = s->height;
    memcpy(o->grid, s->grid, sizeof o->grid);
    o->mode = s->mode;
    double smin = v->spacing[0];
    for (int a = 1; a < 3; a++)
        if (v->spacing[a] < smin)
            smin = v->spacing[a];
    o->step = s->step * smin; /* the scene's step is in voxels */
    o->et_threshold = s->early_termination;
    o->interp = s->trilinear ? SF_INTERP_TRILINEAR : SF_INTERP_NEAREST;
    o->precision = s->precision ? SF_PRECISION_SINGLE : SF_PRECISION_DOUBLE;
    o->classify = s->classify_pre ? SF_CLASSIFY_PRE : SF_CLASSIFY_POST;
    o->gradient_opacity = s->gradient_opacity;
    o->shading = s->shading;
    /* camera-relative light (x right, y up, z towards the viewer) to world */
    double view[3], right[3], up[3];
    for (int a = 0; a < 3; a++)
        view[a] = cam->target[a] - cam->eye[a];
    normalize(view);
    cross(view, cam->up, right);
    normalize(right);
    cross(right, view, up);
    for (int a = 0; a < 3; a++)
        o->light[a] = s->light[0] * right[a] + s->light[1] * up[a] - s->light[2] * view[a];
    o->ka = s->ambient;
    o->kd = s->diffuse;
    o->ks = s->specular;
    o->shininess = s->shininess;
    o->isovalue = s->mode == SF_MODE_Z ? s->isovalue : 0.0;
    o->threads = s->threads;
}

static int make_tf(const sf_scene *s, sf_tf *tf, sf_err *err)
{
    memset(tf, 0, sizeof *tf);
    for (int i = 0; i < s->ncolor; i++)
        if (sf_tf_add_color(tf, s->color[i].v, s->color[i].r, s->color[i].g, s->color[i].b, err))
            return -1;
    for (int i = 0; i < s->nalpha; i++)
        if (sf_tf_add_alpha(tf, s->alpha[i].v, s->alpha[i].a, err))
            return -1;
    tf->step0 = 0; /* opacities are per voxel step */
    return sf_tf_check(tf, err);
}

int sf_pipeline_front_inputs(const sf_camera *cam, const double spacing[3], const sf_kd *kd,
                             const unsigned char *front, const char *source, sf_tree_desc *t, sf_err *err)
{
    t->persp_en = cam->perspective;
    for (int a = 0; a < 3; a++)
        t->view_dir[a] = (cam->target[a] - cam->eye[a]) / spacing[a];
    sf_kd_view_signs(t->view_dir, t->view_sign);
    t->kd = kd;
    t->front = front;
    unsigned char *mux = calloc((size_t)kd->nchips + 1, 1);
    if (!mux)
        return sf_err_set(err, "%s: out of memory", source);
    sf_tree_fronts(kd, t->view_sign, t->persp_en, front, mux);
    int bad = -1;
    for (int c = 0; c < kd->nchips && bad < 0; c++)
        if (mux[c] != front[c])
            bad = c;
    free(mux);
    if (bad >= 0)
        return sf_err_set(err, "%s: chip %d: the tree's front-bit mux disagrees with the camera's order", source, bad);
    return 0;
}

int sf_pipeline_render(const sf_scene *s, int cull, int progress, sf_pipeline *r, sf_err *err)
{
    memset(r, 0, sizeof *r);
    r->sc = *s;
    r->mode = s->mode;
    r->cfg.w = s->w;
    r->cfg.round = s->round;
    sf_renderer *rd = NULL;
    double t0 = sf_now_ms();
    if (load_volume(s, &r->vol, err))
        goto fail;
    r->load_ms = sf_now_ms() - t0;
    if (make_tf(s, &r->tf, err) || make_camera(s, &r->vol, &r->cam, err))
        goto fail;
    make_opts(s, &r->vol, &r->cam, &r->opts);
    r->opts.progress = progress;

    t0 = sf_now_ms();
    if (sf_renderer_new(&r->vol, &r->tf, &r->opts, &rd, err))
        goto fail;
    if (sf_kd_build(&r->full, s->grid, NULL, err))
        goto fail;
    int nb = r->full.nblocks;
    r->empty = calloc((size_t)nb, 1);
    r->keep = calloc((size_t)nb, 1);
    r->ff = calloc((size_t)nb, sizeof *r->ff);
    r->q = calloc((size_t)nb, sizeof *r->q);
    r->front_full = calloc((size_t)nb, 1);
    r->front = calloc((size_t)nb, 1);
    if (!r->empty || !r->keep || !r->ff || !r->q || !r->front_full || !r->front) {
        sf_err_set(err, "%s: out of memory", s->source);
        goto fail;
    }
    for (int b = 0; b < nb; b++) {
        int e = sf_render_block_is_empty(rd, b);
        if (e < 0) {
            sf_err_set(err, "%s: block %d: emptiness test failed", s->source, b);
            goto fail;
        }
        r->empty[b] = (unsigned char)e;
    }
    r->nempty = sf_kd_keep_mask(nb, r->empty, cull, r->keep);
    if (sf_kd_build(&r->kd, s->grid, cull ? r->keep : NULL, err))
        goto fail;
    if (sf_render_blocks(rd, &r->cam, r->keep, r->ff, err))
        goto fail;
    sf_renderer_stats(rd, &r->stats);
    /* Culled blocks were not cast: give them the identity frame they would render to. */
    for (int b = 0; b < nb; b++) {
        if (r->keep[b])
            continue;
        if (sf_fframe_init(&r->ff[b], s->width, s->height, r->mode, err))
            goto fail;
        r->ff[b].block = b;
        sf_kd_block_box(s->grid, r->vol.dims, b, r->ff[b].lo, r->ff[b].hi);
    }
    r->render_ms = sf_now_ms() - t0;

    t0 = sf_now_ms();
    for (int b = 0; b < nb; b++)
        if (sf_fframe_quantize(&r->ff[b], s->w, &r->q[b], err))
            goto fail;
    r->quant_ms = sf_now_ms() - t0;

    sf_camera_kd_fronts(&r->cam, &r->full, r->vol.dims, r->vol.spacing, r->front_full);
    sf_camera_kd_fronts(&r->cam, &r->kd, r->vol.dims, r->vol.spacing, r->front);
    r->tree = (sf_tree_desc){.sc = &r->sc, .nblocks = nb, .keep = r->keep, .mode = r->mode};
    if (sf_pipeline_front_inputs(&r->cam, r->vol.spacing, &r->kd, r->front, s->source, &r->tree, err))
        goto fail;
    sf_renderer_free(rd);
    return 0;
fail:
    sf_renderer_free(rd);
    sf_pipeline_free(r);
    return -1;
}

void sf_pipeline_free(sf_pipeline *r)
{
    if (r->ff)
        for (int b = 0; b < r->full.nblocks; b++)
            sf_fframe_free(&r->ff[b]);
    if (r->q)
        for (int b = 0; b < r->full.nblocks; b++)
            sf_frame_free(&r->q[b]);
    free(r->ff);
    free(r->q);
    free(r->empty);
    free(r->keep);
    free(r->front_full);
    free(r->front);
    sf_kd_free(&r->full);
    sf_kd_free(&r->kd);
    sf_volume_free(&r->vol);
    memset(r, 0, sizeof *r);
}

void sf_pipeline_leaves(const sf_pipeline *r, const sf_kd *kd, const sf_frame **leaves)
{
    for (int i = 0; i < kd->nleaves; i++)
        leaves[i] = &r->q[kd->node[kd->leaf_node[i]].block];
}

void sf_pipeline_fleaves(const sf_pipeline *r, const sf_kd *kd, sf_fframe **leaves)
{
    for (int i = 0; i < kd->nleaves; i++)
        leaves[i] = &r->ff[kd->node[kd->leaf_node[i]].block];
}

void sf_pipeline_keep_string(const sf_pipeline *r, char *buf)
{
    for (int b = 0; b < r->full.nblocks; b++)
        buf[b] = r->keep[b] ? '1' : '0';
    buf[r->full.nblocks] = 0;
}

/* For programs that read the volume themselves (semiframe-mpi: box reads per rank). */
int sf_pipeline_probe(const sf_scene *s, sf_volume_info *info, sf_err *err)
{
    if (s->synth != SF_SCENE_SYNTH_NONE)
        return sf_err_set(err, "%s: the volume is synthetic: there is no file to probe", s->source);
    if (s->raw) {
        static const sf_voxel_type types[] = {SF_VOX_U8, SF_VOX_U16, SF_VOX_I16, SF_VOX_F32};
        double sp[3] = {1, 1, 1};
        if (sf_volume_raw_info(s->file, s->raw_dims, types[s->raw_type], s->raw_big_endian, sp, info, err))
            return -1;
    } else if (sf_volume_probe(s->file, info, err)) {
        return -1;
    }
    if (s->spacing[0] > 0)
        memcpy(info->spacing, s->spacing, sizeof info->spacing);
    for (int a = 0; a < 3; a++)
        if (s->grid[a] > info->dims[a])
            return sf_err_set(err, "%s: block grid %dx%dx%d has more blocks than the volume's %d voxels along %c",
                              s->source, s->grid[0], s->grid[1], s->grid[2], info->dims[a], "xyz"[a]);
    return 0;
}

int sf_pipeline_setup(const sf_scene *s, const int dims[3], const double spacing[3], sf_tf *tf, sf_camera *cam,
                       sf_render_opts *o, sf_err *err)
{
    sf_volume v;
    memset(&v, 0, sizeof v);
    memcpy(v.dims, dims, sizeof v.dims);
    memcpy(v.spacing, spacing, sizeof v.spacing);
    if (make_tf(s, tf, err) || make_camera(s, &v, cam, err))
        return -1;
    make_opts(s, &v, cam, o);
    return 0;
}

int sf_pipeline_model(const sf_pipeline *r, sf_frame *root, int *sat, sf_err *err)
{
    const sf_frame **leaves = calloc((size_t)r->kd.nleaves, sizeof *leaves);
    if (!leaves)
        return sf_err_set(err, "%s: out of memory", r->sc.source);
    sf_pipeline_leaves(r, &r->kd, leaves);
    *sat = 0;
    int rc = sf_tree_composite(&r->kd, leaves, r->front, r->mode, r->cfg, root, NULL, sat, err);
    free(leaves);
    return rc;
}

int sf_pipeline_reference(const sf_pipeline *r, const sf_frame *display, double *max_err_lsb, double *psnr_db,
                          sf_err *err)
{
    sf_fframe **fleaves = calloc((size_t)r->full.nleaves, sizeof *fleaves);
    sf_fframe ref = {0}, ref_disp = {0};
    if (!fleaves)
        return sf_err_set(err, "%s: out of memory", r->sc.source);
    sf_pipeline_fleaves(r, &r->full, fleaves);
    int rc = -1;
    if (!sf_fframe_composite(&r->full, r->front_full, fleaves, &ref, err) &&
        !sf_fframe_background(&ref, r->sc.background, &ref_disp, err)) {
        sf_metrics_error(display, ref_disp.px, max_err_lsb, psnr_db);
        rc = 0;
    }
    free(fleaves);
    sf_fframe_free(&ref);
    sf_fframe_free(&ref_disp);
    return rc;
}

/* The root chip's two inputs: the culled tree of the blocks on each side of the
 * root's split is exactly the root's low (high) subtree, since every node keeps its
 * split from the full hierarchy. Checked: one sf_chip_pixel of the two gives the
 * model's root. */
int sf_pipeline_root_inputs(const sf_pipeline *r, const sf_frame *model, sf_frame side[2], sf_err *err)
{
    const sf_kd *kd = &r->kd;
    memset(side, 0, 2 * sizeof *side);
    if (kd->nchips < 1)
        return sf_err_set(err, "%s: the scene's tree has no chip (one block)", r->sc.source);
    const sf_kd_node *root = &kd->node[kd->chip_node[0]];
    int nb = r->full.nblocks, rc = -1;
    unsigned char *keep = calloc((size_t)nb, 1), *front = calloc((size_t)nb, 1);
    const sf_frame **leaves = calloc((size_t)nb, sizeof *leaves);
    if (!keep || !front || !leaves) {
        sf_err_set(err, "%s: out of memory", r->sc.source);
        goto out;
    }
    for (int s = 0; s < 2; s++) {
        const sf_kd_node *ch = &kd->node[s ? root->high : root->low];
        for (int b = 0; b < nb; b++) {
            int x = b % r->sc.grid[0], y = (b / r->sc.grid[0]) % r->sc.grid[1], z = b / (r->sc.grid[0] * r->sc.grid[1]);
            keep[b] = (unsigned char)(r->keep[b] && x >= ch->glo[0] && x < ch->ghi[0] && y >= ch->glo[1] &&
                                      y < ch->ghi[1] && z >= ch->glo[2] && z < ch->ghi[2]);
        }
        sf_kd sub;
        if (sf_kd_build(&sub, r->sc.grid, keep, err))
            goto out;
        sf_pipeline_leaves(r, &sub, leaves);
        sf_camera_kd_fronts(&r->cam, &sub, r->vol.dims, r->vol.spacing, front);
        int sat = 0;
        int crc = sf_tree_composite(&sub, leaves, front, r->mode, r->cfg, &side[s], NULL, &sat, err);
        sf_kd_free(&sub);
        if (crc)
            goto out;
    }
    size_t n = sf_frame_pixels(model);
    for (size_t i = 0; i < n; i++) {
        uint32_t o[SF_LANES];
        int sat = 0;
        sf_chip_pixel(side[0].px + i * SF_LANES, side[1].px + i * SF_LANES, r->front[0], r->mode, r->cfg, o, &sat);
        if (memcmp(o, model->px + i * SF_LANES, sizeof o)) {
            sf_err_set(err, "%s: pixel %zu: the root chip of the two subtree composites differs from the tree model",
                       r->sc.source, i);
            goto out;
        }
    }
    rc = 0;
out:
    if (rc) {
        sf_frame_free(&side[0]);
        sf_frame_free(&side[1]);
    }
    free(keep);
    free(front);
    free(leaves);
    return rc;
}
