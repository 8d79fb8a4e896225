/* render_fixture.h — the volume and transfer function the ray caster's tests render
 * (tests/test_render_quad.c, tests/test_render_single.c). */
#ifndef RENDER_FIXTURE_H
#define RENDER_FIXTURE_H

#include <string.h>

#include "sf_check.h"
#include "sf_render.h"
#include "sf_synth.h"

/* A 40x36x44 volume, anisotropic: Marschner-Lobb (kind 0) or concentric shells
 * (kind 1) from sf_synth, values in [0, 1]; a failure is the check NAME. */
static int fixture_volume(int kind, sf_volume *v, const char *name)
{
    sf_synth s;
    sf_synth_defaults(&s, kind ? SF_SYNTH_SHELLS : SF_SYNTH_ML);
    int dims[3] = {40, 36, 44};
    sf_err err;
    if (sf_synth_make(&s, dims, v, &err)) {
        check(0, name, "%s", err.msg);
        return -1;
    }
    v->spacing[0] = 1.0;
    v->spacing[1] = 1.3;
    v->spacing[2] = 0.8;
    return 0;
}

static void fixture_tf(sf_tf *tf)
{
    memset(tf, 0, sizeof *tf);
    sf_tf_add_color(tf, 0.0, 0.1, 0.3, 0.9, NULL);
    sf_tf_add_color(tf, 0.6, 1.0, 0.8, 0.4, NULL);
    sf_tf_add_color(tf, 1.0, 0.9, 0.2, 0.1, NULL);
    sf_tf_add_alpha(tf, 0.0, 0.0, NULL);
    sf_tf_add_alpha(tf, 0.45, 0.0, NULL); /* bricks below 0.45 are empty */
    sf_tf_add_alpha(tf, 0.6, 0.3, NULL);
    sf_tf_add_alpha(tf, 1.0, 0.6, NULL);
}

#endif
