/* sf_pipeline.c — from a scene to block semiframes, keep-mask and front bits
 * (see sf_pipeline.h). The only place a scene's keys are turned into renderer
 * options, so `semiframe render` and `semiframe sim` render identically. */
#include "sf_clock.h"
#include "sf_pipeline.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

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
    o->mode = s->mode == SF_SCENE_ISO ? SF_RENDER_ISO : SF_RENDER_VOLUME;
    double smin = v->spacing[0];
    for (int a = 1; a < 3; a++)
        if (v->spacing[a] < smin)
            smin = v->spacing[a];
    o->step = s->step * smin; /* the scene's step is in voxels */
    o->et_threshold = s->early_termination;
    o->interp = s->trilinear ? SF_INTERP_TRILINEAR : SF_INTERP_NEAREST;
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
    o->isovalue = s->isovalue;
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

/* The RTL tree's front inputs. Parallel: the three broadcast view signs, taken
 * from the view direction in voxel coordinates (spacing > 0 keeps the signs);
 * perspective: one bit per chip. Checked against the renderer's bits, so the
 * tree netlist's mux (sf_tree_fronts) gives exactly the order the renderer used. */
static int front_inputs(sf_pipeline *r, sf_err *err)
{
    r->persp_en = r->cam.perspective;
    double vd[3];
    for (int a = 0; a < 3; a++)
        vd[a] = (r->cam.target[a] - r->cam.eye[a]) / r->vol.spacing[a];
    sf_kd_view_signs(vd, r->view_sign);
    unsigned char *mux = calloc((size_t)r->kd.nchips + 1, 1);
    if (!mux)
        return sf_err_set(err, "%s: out of memory", r->sc.source);
    sf_tree_fronts(&r->kd, r->view_sign, r->persp_en, r->front, mux);
    int bad = -1;
    for (int c = 0; c < r->kd.nchips && bad < 0; c++)
        if (mux[c] != r->front[c])
            bad = c;
    free(mux);
    if (bad >= 0)
        return sf_err_set(err, "%s: chip %d: the tree's front-bit mux disagrees with the camera's order", r->sc.source,
                          bad);
    return 0;
}

int sf_pipeline_render(const sf_scene *s, int cull, int progress, sf_pipeline *r, sf_err *err)
{
    memset(r, 0, sizeof *r);
    r->sc = *s;
    r->mode = s->mode == SF_SCENE_ISO ? SF_MODE_Z : SF_MODE_VOLUME;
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
    int nkeep = 0;
    for (int b = 0; b < nb; b++) {
        int e = sf_render_block_is_empty(rd, b);
        if (e < 0) {
            sf_err_set(err, "%s: block %d: emptiness test failed", s->source, b);
            goto fail;
        }
        r->empty[b] = (unsigned char)e;
        r->keep[b] = (unsigned char)(!cull || !e);
        nkeep += r->keep[b];
    }
    if (!nkeep)
        r->keep[0] = 1; /* sf_kd_build keeps block 0 of an all-empty grid: say so here too */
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
    if (front_inputs(r, err))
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
