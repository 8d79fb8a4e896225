/* sf_warn.c — a rendered scene's warnings (see sf_warn.h). */
#include "sf_warn.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>

#if defined(__GNUC__)
__attribute__((format(printf, 2, 3)))
#endif
static void add(sf_warnings *w, const char *fmt, ...)
{
    if (w->n >= SF_WARN_MAX)
        return;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(w->msg[w->n++], sizeof w->msg[0], fmt, ap);
    va_end(ap);
}

/* Where the piecewise-linear opacity (constant beyond its end points) is non-zero:
 * [*lo, *hi], infinite at an open end; 0 when it is zero everywhere. */
static int opacity_support(const sf_tf *tf, double *lo, double *hi)
{
    int first = -1, last = -1;
    for (int i = 0; i < tf->nalpha; i++)
        if (tf->alpha[i][1] > 0) {
            if (first < 0)
                first = i;
            last = i;
        }
    if (first < 0)
        return 0;
    *lo = first == 0 ? -INFINITY : tf->alpha[first - 1][0];
    *hi = last == tf->nalpha - 1 ? INFINITY : tf->alpha[last + 1][0];
    return 1;
}

void sf_pipeline_warnings(const sf_pipeline *r, sf_warnings *w)
{
    w->n = 0;
    const char *src = r->sc.source;
    double vmin = r->vol.vmin, vmax = r->vol.vmax, lo, hi;
    int missed = 0;
    if (r->mode == SF_MODE_Z) {
        if (!(r->sc.isovalue >= vmin && r->sc.isovalue <= vmax)) {
            add(w, "%s: isovalue %.4g is outside the volume's value range %.4g..%.4g: there is no surface", src,
                r->sc.isovalue, vmin, vmax);
            missed = 1;
        }
    } else if (!opacity_support(&r->tf, &lo, &hi)) {
        add(w, "%s: the transfer function's opacity is 0 everywhere (the volume's values are %.4g..%.4g)", src, vmin,
            vmax);
        missed = 1;
    } else if (hi <= vmin || lo >= vmax) {
        add(w, "%s: the transfer function's opacity is non-zero only for values in (%.4g, %.4g), outside the volume's "
               "value range %.4g..%.4g",
            src, lo, hi, vmin, vmax);
        missed = 1;
    }
    int nb = r->full.nblocks;
    if (nb > 0 && r->nempty == nb)
        add(w, "%s: %s empty%s (the volume's values are %.4g..%.4g): the image is the background", src,
            nb == 1 ? "the one block is" : "every block is", missed ? "" : " under the transfer function", vmin, vmax);
}
