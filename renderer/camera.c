/* camera.c — cameras: checking, framing a volume, orbits, the per-frame view
 * (orthonormal frame, pixel rays, projected rectangles) and the tree's front bits. */
#include <math.h>
#include <string.h>

#include "render_internal.h"

static double dot3(const double a[3], const double b[3]) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
static void cross3(const double a[3], const double b[3], double c[3])
{
    c[0] = a[1] * b[2] - a[2] * b[1];
    c[1] = a[2] * b[0] - a[0] * b[2];
    c[2] = a[0] * b[1] - a[1] * b[0];
}
static double norm3(double a[3])
{
    double n = sqrt(dot3(a, a));
    if (n > 0.0)
        for (int i = 0; i < 3; i++)
            a[i] /= n;
    return n;
}

int sf_camera_check(const sf_camera *c, sf_err *err)
{
    for (int i = 0; i < 3; i++)
        if (!isfinite(c->eye[i]) || !isfinite(c->target[i]) || !isfinite(c->up[i]))
            return sf_err_set(err, "camera: eye, target and up must be finite");
    double f[3] = {c->target[0] - c->eye[0], c->target[1] - c->eye[1], c->target[2] - c->eye[2]};
    double u[3] = {c->up[0], c->up[1], c->up[2]}, r[3];
    if (!(norm3(f) > 0.0))
        return sf_err_set(err, "camera: eye and target coincide, no view direction");
    if (!(norm3(u) > 0.0))
        return sf_err_set(err, "camera: up vector is zero");
    cross3(f, u, r);
    if (!(sqrt(dot3(r, r)) > 1e-9))
        return sf_err_set(err, "camera: up vector is parallel to the view direction");
    if (c->perspective) {
        if (!(c->fov_y > 0.0 && c->fov_y < 180.0))
            return sf_err_set(err, "camera: fov_y %g degrees must be in (0, 180)", c->fov_y);
    } else if (!(c->view_height > 0.0 && isfinite(c->view_height))) {
        return sf_err_set(err, "camera: view_height %g must be > 0", c->view_height);
    }
    return 0;
}

/* Centre and bounding-sphere radius of the volume's world box [0, (N-1)*spacing]. */
static void volume_sphere(const int dims[3], const double sp[3], double centre[3], double *radius)
{
    double r2 = 0.0, minsp = sp[0];
    for (int a = 0; a < 3; a++) {
        double ext = (double)(dims[a] - 1) * sp[a];
        centre[a] = 0.5 * ext;
        r2 += 0.25 * ext * ext;
        if (sp[a] < minsp)
            minsp = sp[a];
    }
    *radius = sqrt(r2);
    if (*radius < 0.5 * minsp) /* a one-voxel volume still gets a window */
        *radius = 0.5 * minsp;
}

void sf_camera_fit(const int dims[3], const double spacing[3], const double dir[3], const double up[3],
                   int perspective, sf_camera *c)
{
    double ctr[3], R;
    volume_sphere(dims, spacing, ctr, &R);
    double d[3] = {dir[0], dir[1], dir[2]};
    if (!(norm3(d) > 0.0)) {
        d[0] = 0.0;
        d[1] = -1.0;
        d[2] = 0.0;
    }
    double u[3] = {0.0, 0.0, 1.0};
    if (up)
        memcpy(u, up, sizeof u);
    double x[3];
    cross3(d, u, x);
    if (!(sqrt(dot3(x, x)) > 1e-9 * sqrt(dot3(u, u)))) { /* up along the view: pick another */
        u[0] = 0.0;
        u[1] = fabs(d[1]) < 0.9 ? 1.0 : 0.0;
        u[2] = fabs(d[1]) < 0.9 ? 0.0 : 1.0;
        if (fabs(d[1]) >= 0.9) {
            u[0] = 1.0;
            u[2] = 0.0;
        }
    }
    memset(c, 0, sizeof *c);
    c->perspective = perspective;
    c->fov_y = 30.0;
    double margin = 1.05;
    double dist = perspective ? margin * R / sin(0.5 * c->fov_y * M_PI / 180.0) : 2.0 * R;
    c->view_height = 2.0 * R * margin;
    for (int a = 0; a < 3; a++) {
        c->target[a] = ctr[a];
        c->eye[a] = ctr[a] + d[a] * dist;
        c->up[a] = u[a];
    }
}

void sf_camera_orbit(const int dims[3], const double spacing[3], int i, int k, double elevation_deg,
                     int perspective, sf_camera *c)
{
    double th = k > 0 ? 2.0 * M_PI * (double)i / (double)k : 0.0;
    double ph = elevation_deg * M_PI / 180.0;
    double dir[3] = {sin(th) * cos(ph), -cos(th) * cos(ph), sin(ph)};
    double up[3] = {0.0, 0.0, 1.0};
    sf_camera_fit(dims, spacing, dir, up, perspective, c);
}

void sf_camera_kd_fronts(const sf_camera *c, const sf_kd *kd, const int dims[3], const double spacing[3],
                         unsigned char *front)
{
    /* Voxel coordinates are world / spacing: the view direction keeps its signs, the
     * eye is divided through. */
    double vd[3], eye[3];
    for (int a = 0; a < 3; a++) {
        vd[a] = (c->target[a] - c->eye[a]) / spacing[a];
        eye[a] = c->eye[a] / spacing[a];
    }
    sf_kd_fronts(kd, dims, vd, c->perspective ? eye : NULL, front);
}

int sf_view_make(const sf_camera *c, const sf_renderer *r, sf_view *v, sf_err *err)
{
    if (sf_camera_check(c, err))
        return -1;
    memset(v, 0, sizeof *v);
    v->perspective = c->perspective;
    v->width = r->o.width;
    v->height = r->o.height;
    double u[3];
    for (int a = 0; a < 3; a++) {
        v->eye[a] = c->eye[a];
        v->fwd[a] = c->target[a] - c->eye[a];
        u[a] = c->up[a];
    }
    norm3(v->fwd);
    cross3(v->fwd, u, v->right);
    norm3(v->right);
    cross3(v->right, v->fwd, v->upv);
    norm3(v->upv);
    v->pix = c->perspective ? 2.0 * tan(0.5 * c->fov_y * M_PI / 180.0) / (double)v->height
                            : c->view_height / (double)v->height;
    double ctr[3], R, rel[3];
    volume_sphere(r->dims, r->sp, ctr, &R);
    for (int a = 0; a < 3; a++)
        rel[a] = ctr[a] - v->eye[a];
    if (c->perspective) {
        double dist = sqrt(dot3(rel, rel));
        v->t_base = dist;
        v->znear = dist - R > 0.0 ? dist - R : 0.0;
        v->zfar = dist + R;
    } else {
        double tc = dot3(rel, v->fwd);
        v->t_base = tc;
        v->znear = tc - R;
        v->zfar = tc + R;
    }
    if (r->o.znear != 0.0 || r->o.zfar != 0.0) {
        v->znear = r->o.znear;
        v->zfar = r->o.zfar;
    }
    return 0;
}

void sf_view_ray(const sf_view *v, int x, int y, double o[3], double d[3])
{
    double sx = ((double)x + 0.5 - 0.5 * (double)v->width) * v->pix;
    double sy = (0.5 * (double)v->height - ((double)y + 0.5)) * v->pix;
    if (v->perspective) {
        for (int a = 0; a < 3; a++) {
            o[a] = v->eye[a];
            d[a] = v->fwd[a] + sx * v->right[a] + sy * v->upv[a];
        }
        norm3(d);
    } else {
        for (int a = 0; a < 3; a++) {
            o[a] = v->eye[a] + sx * v->right[a] + sy * v->upv[a];
            d[a] = v->fwd[a];
        }
    }
}

void sf_view_rect(const sf_view *v, const double a[3], const double b[3], int rect[4])
{
    double xmin = INFINITY, xmax = -INFINITY, ymin = INFINITY, ymax = -INFINITY;
    rect[0] = rect[1] = 0;
    rect[2] = v->width;
    rect[3] = v->height;
    for (int i = 0; i < 8; i++) {
        double p[3] = {(i & 1) ? b[0] : a[0], (i & 2) ? b[1] : a[1], (i & 4) ? b[2] : a[2]}, rel[3];
        for (int k = 0; k < 3; k++)
            rel[k] = p[k] - v->eye[k];
        double z = dot3(rel, v->fwd), sx = dot3(rel, v->right), sy = dot3(rel, v->upv);
        if (v->perspective) {
            /* A corner at or behind the eye plane: the projection is unbounded. */
            if (!(z > 1e-9 * (fabs(sx) + fabs(sy) + 1.0)))
                return;
            sx /= z;
            sy /= z;
        }
        double px = sx / v->pix + 0.5 * (double)v->width - 0.5;
        double py = 0.5 * (double)v->height - sy / v->pix - 0.5;
        xmin = fmin(xmin, px);
        xmax = fmax(xmax, px);
        ymin = fmin(ymin, py);
        ymax = fmax(ymax, py);
    }
    /* One pixel of margin each side: the rectangle is only a bound, the ray-box test
     * inside sf_cast_ray decides. */
    double x0 = floor(xmin) - 1.0, x1 = ceil(xmax) + 2.0, y0 = floor(ymin) - 1.0, y1 = ceil(ymax) + 2.0;
    rect[0] = x0 < 0.0 ? 0 : x0 > v->width ? v->width : (int)x0;
    rect[1] = y0 < 0.0 ? 0 : y0 > v->height ? v->height : (int)y0;
    rect[2] = x1 < 0.0 ? 0 : x1 > v->width ? v->width : (int)x1;
    rect[3] = y1 < 0.0 ? 0 : y1 > v->height ? v->height : (int)y1;
    if (rect[2] < rect[0])
        rect[2] = rect[0];
    if (rect[3] < rect[1])
        rect[3] = rect[1];
}
