/* test_volume_synth.c — synthetic volumes against their analytic functions.
 *
 * Checks: every voxel equals the analytic function at its voxel centre (and a
 * mis-mapped lattice is caught); values at points worked out by hand from the
 * published definitions; analytic gradients against finite differences of the
 * function; the ramp's trilinear interpolation and central differences exact to
 * the bit on a 2^k+1 lattice; spec parsing and bad sizes.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sf_check.h"
#include "sf_synth.h"

/* Largest |voxel - f(voxel centre)| with the lattice mapping x = -1 + 2 i / (n - 1 + skew). */
static double lattice_error(const sf_synth *s, const sf_volume *v, double skew)
{
    double worst = 0;
    const int *d = v->dims;
    for (int k = 0; k < d[2]; k++)
        for (int j = 0; j < d[1]; j++)
            for (int i = 0; i < d[0]; i++) {
                double x = -1.0 + 2.0 * i / (d[0] - 1 + skew), y = -1.0 + 2.0 * j / (d[1] - 1 + skew),
                       z = -1.0 + 2.0 * k / (d[2] - 1 + skew);
                double e = fabs(sf_volume_at(v, i, j, k) - (float)sf_synth_eval(s, x, y, z));
                worst = e > worst ? e : worst;
            }
    return worst;
}

static double trilinear(const sf_volume *v, double x, double y, double z)
{
    int i = (int)floor(x), j = (int)floor(y), k = (int)floor(z);
    i = i >= v->dims[0] - 1 ? v->dims[0] - 2 : i;
    j = j >= v->dims[1] - 1 ? v->dims[1] - 2 : j;
    k = k >= v->dims[2] - 1 ? v->dims[2] - 2 : k;
    double fx = x - i, fy = y - j, fz = z - k, r = 0;
    for (int c = 0; c < 8; c++) {
        int a = c & 1, b = c >> 1 & 1, e = c >> 2;
        r += (a ? fx : 1 - fx) * (b ? fy : 1 - fy) * (e ? fz : 1 - fz) * sf_volume_at(v, i + a, j + b, k + e);
    }
    return r;
}

static unsigned long long rng = 88172645463325252ULL;
static double urand(void)
{
    rng ^= rng << 13;
    rng ^= rng >> 7;
    rng ^= rng << 17;
    return (double)(rng >> 11) / 9007199254740992.0;
}

static sf_synth synth_default(sf_synth_kind kind)
{
    sf_synth s;
    sf_synth_defaults(&s, kind);
    return s;
}

/* Marschner-Lobb with fM = 5 instead of 6: the wrong variant of its checks. */
static sf_synth ml_wrong_fm(void)
{
    sf_synth s = synth_default(SF_SYNTH_ML);
    s.ml_fm = 5;
    return s;
}

/* Every voxel equals the analytic function at its voxel centre, for every kind. */
static void test_voxel_centres(void)
{
    static const sf_synth_kind kinds[4] = {SF_SYNTH_ML, SF_SYNTH_SHEPP_LOGAN, SF_SYNTH_SHELLS, SF_SYNTH_RAMP};
    const int dims[3] = {21, 17, 13};
    for (int n = 0; n < 4; n++) {
        sf_synth s;
        sf_synth_defaults(&s, kinds[n]);
        sf_volume v;
        sf_err e = {""};
        if (sf_synth_make(&s, dims, &v, &e)) {
            check(0, "synth_make", "%s: %s", sf_synth_name(kinds[n]), e.msg);
            continue;
        }
        double err0 = lattice_error(&s, &v, 0), err1 = lattice_error(&s, &v, 1);
        check(err0 == 0 && v.dims[0] == 21 && v.dims[2] == 13 && v.spacing[0] == 1,
              "synth_voxel_centres", "%s %dx%dx%d: max |voxel - f(centre)| = %g", sf_synth_name(kinds[n]),
              dims[0], dims[1], dims[2], err0);
        check(err1 > 1e-3, "synth_voxel_centres_wrong_variant",
              "%s: the same check with the lattice mapped over n instead of n-1 reports %g",
              sf_synth_name(kinds[n]), err1);
        /* The voxel-coordinate form agrees with the normalized one. */
        double ev = sf_synth_eval_voxel(&s, dims, 10, 8, 6) - sf_synth_eval(&s, 0, 0, 0);
        check(fabs(ev) < 1e-15, "synth_eval_voxel", "%s: f at the centre voxel (10,8,6) = f(0,0,0) "
              "(diff %g)", sf_synth_name(kinds[n]), ev);
        sf_volume_free(&v);
    }
}

/* Hand values from the definitions (sf_synth.h cites them). */
static void test_hand_values(void)
{
    sf_synth ml = synth_default(SF_SYNTH_ML), sl = synth_default(SF_SYNTH_SHEPP_LOGAN),
             sh = synth_default(SF_SYNTH_SHELLS), rp = synth_default(SF_SYNTH_RAMP);
    struct {
        const char *what;
        const sf_synth *s;
        double x, y, z, want;
    } hv[] = {
        /* ML: (1 - sin(pi z/2) + a (1 + cos(2 pi 6 cos(pi r/2)))) / (2 (1 + a)), a = 1/4 */
        {"ML centre: (1 - 0 + 0.25*2)/2.5", &ml, 0, 0, 0, 0.6},
        {"ML top: (1 - 1 + 0.5)/2.5", &ml, 0, 0, 1, 0.2},
        {"ML bottom: (1 + 1 + 0.5)/2.5", &ml, 0, 0, -1, 1.0},
        /* r = 2/3: cos(pi/3) = 1/2, cos(2 pi 6 / 2) = cos(6 pi) = 1 */
        {"ML r=2/3, z=0: rho_r = 1", &ml, 2.0 / 3.0, 0, 0, 0.6},
        /* r = 1: cos(pi/2) = 0 -> rho_r = 1 as well; r with cos(pi r/2) = 1/12 -> cos(pi) = -1 */
        {"ML cos(pi r/2)=1/12: rho_r = -1", &ml, 2.0 / M_PI * acos(1.0 / 12.0), 0, 0, 0.4},
        /* Shepp-Logan modified: brain = 1 - 0.8 */
        {"Shepp-Logan centre: 1 - 0.8", &sl, 0, 0, 0, 0.2},
        {"Shepp-Logan right ventricle: 1 - 0.8 - 0.2, exactly", &sl, 0.22, 0, 0, 0.0},
        {"Shepp-Logan skull rim (inside I, outside II)", &sl, 0, 0.90, 0, 1.0},
        {"Shepp-Logan outside", &sl, 0.9, 0.9, 0.9, 0.0},
        {"Shepp-Logan blob VI centre (0,0.1,0.25): inside I, II, VI (V ends at 1.95 > 1)", &sl, 0, 0.1, 0.25, 0.3},
        /* Shells: 0.5 - 0.5 cos(2 pi 4 rho) */
        {"shells rho=0", &sh, 0, 0, 0, 0.0},
        {"shells peak rho=1/8", &sh, 0, 0.125, 0, 1.0},
        {"shells trough rho=1/4", &sh, 0.25, 0, 0, 0.0},
        {"shells outside", &sh, 1, 1, 0, 0.0},
        {"ramp 1x+2y+3z at (0.5,-0.25,1)", &rp, 0.5, -0.25, 1, 0.5 - 0.5 + 3},
    };
    int nh = (int)(sizeof hv / sizeof hv[0]), bad = 0;
    for (int i = 0; i < nh; i++) {
        double got = sf_synth_eval(hv[i].s, hv[i].x, hv[i].y, hv[i].z);
        if (fabs(got - hv[i].want) > 1e-12 || (hv[i].want == 0 && got != 0)) {
            bad++;
            check(0, "synth_hand_values", "%s: got %.15g want %.15g", hv[i].what, got, hv[i].want);
        }
    }
    check(bad == 0, "synth_hand_values", "%d values worked out by hand from the published definitions", nh);
    /* Wrong variant: ML with fM = 5 misses the hand value at cos(pi r/2) = 1/12. */
    sf_synth ml5 = ml_wrong_fm();
    double g5 = sf_synth_eval(&ml5, 2.0 / M_PI * acos(1.0 / 12.0), 0, 0);
    check(fabs(g5 - 0.4) > 1e-3, "synth_hand_values_wrong_variant", "ML with fM=5 gives %.6f there, "
          "not 0.4", g5);
}

/* Analytic gradients against central differences of the function (h = 1e-6). */
static void test_gradients(void)
{
    sf_synth ml = synth_default(SF_SYNTH_ML), sl = synth_default(SF_SYNTH_SHEPP_LOGAN),
             sh = synth_default(SF_SYNTH_SHELLS), rp = synth_default(SF_SYNTH_RAMP);
    const sf_synth *gs[3] = {&ml, &sh, &rp};
    for (int n = 0; n < 3; n++) {
        double worst = 0, worst_wrong = 0;
        for (int t = 0; t < 2000; t++) {
            double p[3] = {urand() * 1.8 - 0.9, urand() * 1.8 - 0.9, urand() * 1.8 - 0.9}, g[3];
            sf_synth_gradient(gs[n], p[0], p[1], p[2], g);
            for (int a = 0; a < 3; a++) {
                double q[3] = {p[0], p[1], p[2]}, r[3] = {p[0], p[1], p[2]};
                q[a] += 1e-6;
                r[a] -= 1e-6;
                double fd = (sf_synth_eval(gs[n], q[0], q[1], q[2]) - sf_synth_eval(gs[n], r[0], r[1], r[2])) / 2e-6;
                double scale = 1 + fabs(fd);
                worst = fmax(worst, fabs(g[a] - fd) / scale);
                /* Wrong variant: the gradient of the neighbouring axis. */
                worst_wrong = fmax(worst_wrong, fabs(g[(a + 1) % 3] - fd) / scale);
            }
        }
        check(worst < 1e-6, "synth_gradient", "%s: analytic gradient vs central differences of f, "
              "2000 points: max rel error %.2g", sf_synth_name(gs[n]->kind), worst);
        check(worst_wrong > 1e-3, "synth_gradient_wrong_variant", "%s: swapped axes report %.2g",
              sf_synth_name(gs[n]->kind), worst_wrong);
    }
    double gdummy[3];
    check(sf_synth_gradient(&sl, 0, 0, 0, gdummy) == -1, "synth_gradient_shepp",
          "Shepp-Logan (piecewise constant) reports no gradient");
}

/* Ramp on 33 x 17 x 65 (n-1 powers of two): every sample is a short binary
 * fraction, so trilinear interpolation at dyadic points and central differences
 * are exact to the bit. */
static void test_ramp(void)
{
    sf_synth rp = synth_default(SF_SYNTH_RAMP);
    const int rd[3] = {33, 17, 65};
    sf_volume v;
    sf_err e;
    if (sf_synth_make(&rp, rd, &v, &e)) {
        check(0, "synth_ramp", "%s", e.msg);
    } else {
        double wi = 0, wg = 0, wg_wrong = 0;
        for (int t = 0; t < 5000; t++) {
            /* dyadic sample points, multiples of 1/64 voxel */
            double x = floor(urand() * 32 * 64) / 64, y = floor(urand() * 16 * 64) / 64,
                   z = floor(urand() * 64 * 64) / 64;
            wi = fmax(wi, fabs(trilinear(&v, x, y, z) - sf_synth_eval_voxel(&rp, rd, x, y, z)));
            int i = 1 + (int)(urand() * 31), j = 1 + (int)(urand() * 15), k = 1 + (int)(urand() * 63);
            double g[3], cd[3] = {
                (sf_volume_at(&v, i + 1, j, k) - sf_volume_at(&v, i - 1, j, k)) / 2.0,
                (sf_volume_at(&v, i, j + 1, k) - sf_volume_at(&v, i, j - 1, k)) / 2.0,
                (sf_volume_at(&v, i, j, k + 1) - sf_volume_at(&v, i, j, k - 1)) / 2.0};
            sf_synth_gradient_voxel(&rp, rd, i, j, k, g);
            for (int a = 0; a < 3; a++) {
                wg = fmax(wg, fabs(cd[a] - g[a]));
                /* wrong variant: forgetting the chain rule dx/di = 2/(n-1) */
                wg_wrong = fmax(wg_wrong, fabs(cd[a] - rp.ramp[a]));
            }
        }
        check(wi == 0, "synth_ramp_trilinear", "ramp 33x17x65: trilinear at 5000 dyadic points "
              "vs the analytic value: max error %g", wi);
        check(wg == 0, "synth_ramp_gradient", "ramp: central differences vs the analytic gradient "
              "per voxel (a,b,c)*2/(n-1): max error %g", wg);
        check(wg_wrong > 0.1, "synth_ramp_gradient_wrong_variant", "without the 2/(n-1) factor: %g",
              wg_wrong);
        sf_volume_free(&v);
    }
}

/* Marschner-Lobb on its standard 41^3 lattice: trilinear error, measured (the
 * number the renderer's accuracy report starts from) and bounded by the signal
 * range; the bound check must fail for a clearly wrong function. */
static void test_ml_trilinear(void)
{
    sf_synth ml = synth_default(SF_SYNTH_ML), ml5 = ml_wrong_fm();
    const int md[3] = {41, 41, 41};
    sf_volume v;
    sf_err e;
    if (!sf_synth_make(&ml, md, &v, &e)) {
        double rms = 0, rms_wrong = 0;
        int n = 20000;
        for (int t = 0; t < n; t++) {
            double x = urand() * 40, y = urand() * 40, z = urand() * 40;
            double d = trilinear(&v, x, y, z) - sf_synth_eval_voxel(&ml, md, x, y, z);
            double dw = trilinear(&v, x, y, z) - sf_synth_eval_voxel(&ml5, md, x, y, z);
            rms += d * d;
            rms_wrong += dw * dw;
        }
        rms = sqrt(rms / n);
        rms_wrong = sqrt(rms_wrong / n);
        check(rms > 0.005 && rms < 0.1 && v.vmin >= 0 && v.vmax <= 1, "synth_ml_trilinear",
              "Marschner-Lobb 41^3: trilinear RMS error vs analytic %.4f of range [%.3f, %.3f]", rms,
              v.vmin, v.vmax);
        check(rms_wrong > 2 * rms, "synth_ml_trilinear_wrong_variant",
              "against fM=5 instead: RMS %.4f", rms_wrong);
        sf_volume_free(&v);
    } else
        check(0, "synth_ml_trilinear", "%s", e.msg);
}

/* Specs with parameters parse; bad specs fail naming the spec. */
static void test_parse(void)
{
    sf_synth p;
    sf_err e = {""};
    int ok = !sf_synth_parse("ml:fm=4,alpha=0.5", &p, &e) && p.kind == SF_SYNTH_ML && p.ml_fm == 4 &&
             p.ml_alpha == 0.5 && !sf_synth_parse("shells:n=7", &p, &e) && p.shells == 7 &&
             !sf_synth_parse("ramp:a=0,b=-1,d=5", &p, &e) && p.ramp[1] == -1 && p.ramp[2] == 3 &&
             p.ramp[3] == 5 && !sf_synth_parse("shepp-logan", &p, &e);
    check(ok, "synth_parse", "specs with parameters parse (%s)", e.msg);
    const char *badspec[] = {"blob", "ml:fm", "ml:fm=x", "shells:n=0", "shells:n=2.5", "ramp:e=1", "ml:n=3"};
    int nbad = 0;
    for (size_t i = 0; i < sizeof badspec / sizeof badspec[0]; i++) {
        sf_err be = {""};
        if (sf_synth_parse(badspec[i], &p, &be) == -1 && strstr(be.msg, badspec[i]) && !strchr(be.msg, '\n'))
            nbad++;
        else
            check(0, "synth_parse_bad", "'%s' gave '%s'", badspec[i], be.msg);
    }
    check(nbad == (int)(sizeof badspec / sizeof badspec[0]), "synth_parse_bad",
          "%d bad specs each fail with a message naming the spec", nbad);
}

/* A zero size and one beyond SF_SYNTH_MAX_DIM are refused. */
static void test_bad_size(void)
{
    sf_synth ml = synth_default(SF_SYNTH_ML);
    const int zd[3] = {0, 4, 4}, hd[3] = {4, 4, SF_SYNTH_MAX_DIM + 1};
    sf_volume v;
    sf_err e1 = {""}, e2 = {""};
    int r1 = sf_synth_make(&ml, zd, &v, &e1), r2 = sf_synth_make(&ml, hd, &v, &e2);
    check(r1 == -1 && r2 == -1 && strstr(e1.msg, "synthetic") && strstr(e2.msg, "size along z"),
          "synth_bad_size", "%s | %s", e1.msg, e2.msg);
}

int main(void)
{
    test_voxel_centres();
    test_hand_values();
    test_gradients();
    test_ramp();
    test_ml_trilinear();
    test_parse();
    test_bad_size();
    return check_exit();
}
