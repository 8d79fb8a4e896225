/* sf_background.c — the display image: the background composited behind the root
 * as one more opaque semiframe, with the chip's own operators (see sf_tree.h). */
#include "sf_tree.h"

int sf_frame_background(const sf_frame *root, const double bg[3], int round, sf_frame *out, int *sat, sf_err *err)
{
    for (int c = 0; c < 3; c++)
        if (!(bg[c] >= 0.0 && bg[c] <= 1.0))
            return sf_err_set(err, "background colour %g %g %g: components must be in [0,1]", bg[0], bg[1], bg[2]);
    if (sf_frame_init(out, root->width, root->height, root->w, root->mode, err))
        return -1;
    sf_chip_cfg cfg = {root->w, round};
    uint32_t b[SF_LANES];
    for (int c = 0; c < 3; c++)
        b[c] = sf_unorm(bg[c], root->w);
    /* Volume: an opaque semiframe (T = 0) behind the root. Z mode: the farthest
     * depth, in front so that a tie (no hit) shows the background. */
    b[SF_LANE_T] = root->mode == SF_MODE_Z ? sf_max(root->w) : 0;
    size_t n = sf_frame_pixels(root);
    for (size_t i = 0; i < n; i++) {
        const uint32_t *p = root->px + i * SF_LANES;
        uint32_t *o = out->px + i * SF_LANES;
        if (root->mode == SF_MODE_Z)
            sf_zmin(b, p, o);
        else
            sf_over(p, b, o, cfg, sat);
    }
    return 0;
}
