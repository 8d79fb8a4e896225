/* sf_randframe.c — random valid semiframes (see sf_randframe.h). */
#include "sf_randframe.h"

uint64_t sf_rand_next(uint64_t *s)
{
    uint64_t z = (*s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

uint32_t sf_rand_below(uint64_t *s, uint32_t n)
{
    /* 64-bit draw reduced by multiply-shift: bias below 2^-32, irrelevant for tests. */
    return (uint32_t)(((sf_rand_next(s) >> 32) * (uint64_t)n) >> 32);
}

/* A volume pixel with C <= max - T on every channel. */
static void volume_pixel(uint64_t *s, uint32_t m, uint32_t *p)
{
    uint32_t kind = sf_rand_below(s, 16), t;
    switch (kind) {
    case 0: /* identity: what a ray that misses the block leaves */
    case 1:
        p[0] = p[1] = p[2] = 0;
        p[3] = m;
        return;
    case 2: /* opaque */
        t = 0;
        break;
    case 3: /* nearly transparent */
        t = m - sf_rand_below(s, 4);
        break;
    default:
        t = sf_rand_below(s, m + 1);
        break;
    }
    p[3] = t;
    for (int c = 0; c < 3; c++) {
        uint32_t room = m - t;
        /* a quarter of the channels sit exactly on the invariant's boundary */
        p[c] = sf_rand_below(s, 4) == 0 ? room : sf_rand_below(s, room + 1);
    }
}

static void z_pixel(uint64_t *s, uint32_t m, uint32_t *p)
{
    for (int c = 0; c < 3; c++)
        p[c] = sf_rand_below(s, m + 1);
    uint32_t kind = sf_rand_below(s, 8);
    if (kind == 0)
        p[3] = 0;
    else if (kind == 1)
        p[3] = m; /* the empty-block value: farthest */
    else
        p[3] = (m / 16) * sf_rand_below(s, 16); /* 16 levels: frequent ties */
}

int sf_frame_random(sf_frame *f, int width, int height, int w, sf_mode mode, uint64_t seed, int block, sf_err *err)
{
    if (sf_frame_init(f, width, height, w, mode, err))
        return -1;
    f->block = block;
    uint64_t s = seed;
    uint32_t m = sf_max(w);
    size_t n = sf_frame_pixels(f);
    for (size_t i = 0; i < n; i++) {
        uint32_t *p = f->px + i * SF_LANES;
        if (mode == SF_MODE_Z)
            z_pixel(&s, m, p);
        else
            volume_pixel(&s, m, p);
    }
    return 0;
}
