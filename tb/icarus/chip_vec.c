/* chip_vec.c — the vector writer (see chip_vec.h; the format is docs/vectors.md).
 *
 * Every 1-bit port is one hex digit (0, 1 or x) so that "don't care" can be marked
 * per signal with $readmemh's own x digit; tdata is W hex digits (4W bits), lane 3
 * (A) first, the tdata packing read most significant digit first. */
#include "chip_vec.h"

#include <errno.h>
#include <string.h>
#include <sys/stat.h>

static void put_digit(FILE *f, int bit) { fputc(bit ? '1' : '0', f); }

/* tdata as W hex digits, most significant first: bit k of tdata is bit k%W of lane k/W. */
static void put_tdata(FILE *f, const uint32_t px[SF_LANES], int w, int x_low_nibble)
{
    for (int d = w - 1; d >= 0; d--) {
        if (d == 0 && x_low_nibble) {
            fputc('x', f);
            continue;
        }
        unsigned v = 0;
        for (int k = 0; k < 4; k++) {
            int bit = 4 * d + k;
            v |= ((px[bit / w] >> (bit % w)) & 1u) << k;
        }
        fputc("0123456789abcdef"[v], f);
    }
}

static FILE *open_in(const char *dir, const char *name, sf_err *err)
{
    char path[4096];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    FILE *f = fopen(path, "w");
    if (!f)
        sf_err_set(err, "%s: cannot create: %s", path, strerror(errno));
    return f;
}

int chip_vec_open(chip_vec *v, const char *dir, int w, int round, int mul_levels, int out_depth,
                  sf_err *err)
{
    memset(v, 0, sizeof *v);
    v->flip_beat = -1;
    if (strlen(dir) >= sizeof v->dir)
        return sf_err_set(err, "%s: path too long", dir);
    if (sf_chip_cyc_init(&v->cm, (sf_chip_cfg){w, round}, mul_levels, out_depth, err))
        return -1;
    if (mkdir(dir, 0777) && errno != EEXIST)
        return sf_err_set(err, "%s: cannot create directory: %s", dir, strerror(errno));
    snprintf(v->dir, sizeof v->dir, "%s", dir);
    v->w = w;
    v->round = round;
    v->mul_levels = mul_levels;
    v->out_depth = out_depth;
    if (!(v->fin = open_in(dir, "in.hex", err)))
        return -1;
    if (!(v->fexp = open_in(dir, "exp.hex", err))) {
        fclose(v->fin);
        return -1;
    }
    fprintf(v->fin, "// semiframe chip vectors (docs/vectors.md): inputs, one cycle a line\n"
                    "// rst cfg_zmode cfg_b_front a_tvalid a_tuser a_tlast b_tvalid b_tuser b_tlast m_tready"
                    " _ a_tdata[%d] _ b_tdata[%d]\n", 4 * w, 4 * w);
    fprintf(v->fexp, "// semiframe chip vectors (docs/vectors.md): expected outputs, x = don't care\n"
                     "// a_tready b_tready m_tvalid m_tuser m_tlast stat_sat stat_sync_err _ m_tdata[%d]\n",
            4 * w);
    return 0;
}

int chip_vec_cycle(chip_vec *v, const sf_chip_in *in, int x_a_lane0, sf_chip_out *out, sf_err *err)
{
    FILE *f = v->fin;
    int ctl[10] = {in->rst, in->cfg_zmode, in->cfg_b_front, in->a_valid, in->a.user, in->a.last,
                   in->b_valid, in->b.user, in->b.last, in->m_ready};
    for (int i = 0; i < 10; i++)
        put_digit(f, ctl[i]);
    fputc('_', f);
    put_tdata(f, in->a.px, v->w, x_a_lane0);
    fputc('_', f);
    put_tdata(f, in->b.px, v->w, 0);
    fputc('\n', f);

    sf_chip_cyc_eval(&v->cm, in, out);
    f = v->fexp;
    if (!v->reset_seen && !in->rst) {
        /* Before any reset nothing is defined (the model's zeros are its choice). */
        fputs("xxxxxxx_", f);
        for (int d = 0; d < v->w; d++)
            fputc('x', f);
        fputc('\n', f);
        sf_chip_cyc_step(&v->cm, in);
        v->cycles++;
        return 0;
    }
    put_digit(f, out->a_ready);
    put_digit(f, out->b_ready);
    put_digit(f, out->m_valid);
    if (out->m_valid) {
        put_digit(f, out->m.user);
        put_digit(f, out->m.last);
    } else {
        fputs("xx", f); /* tuser/tlast undefined without tvalid */
    }
    if (v->reset_seen) {
        put_digit(f, out->stat_sat);
        put_digit(f, out->stat_sync_err);
    } else {
        fputs("xx", f); /* sticky flags are undefined until the first reset edge */
    }
    fputc('_', f);
    if (out->m_valid) {
        sf_chip_beat m = out->m;
        if (v->offers == v->flip_beat)
            m.px[0] ^= 1u; /* the canary: one wrong expected bit */
        put_tdata(f, m.px, v->w, 0);
        v->offers++;
        v->beats_out += in->m_ready != 0;
    } else {
        for (int d = 0; d < v->w; d++)
            fputc('x', f);
    }
    fputc('\n', f);
    v->checked_lines++;

    sf_chip_cyc_step(&v->cm, in);
    if (in->rst)
        v->reset_seen = 1;
    v->cycles++;
    if (ferror(v->fin) || ferror(v->fexp))
        return sf_err_set(err, "%s: write error", v->dir);
    return 0;
}

int chip_vec_close(chip_vec *v, sf_err *err)
{
    int bad = fclose(v->fin) != 0;
    bad |= fclose(v->fexp) != 0;
    if (bad)
        return sf_err_set(err, "%s: write error", v->dir);
    FILE *m = open_in(v->dir, "meta.txt", err);
    if (!m)
        return -1;
    fprintf(m, "W %d\nROUND %d\nMUL_LEVELS %d\nOUT_DEPTH %d\nCYCLES %ld\nBEATS_OUT %ld\n", v->w, v->round,
            v->mul_levels, v->out_depth, v->cycles, v->beats_out);
    if (fclose(m))
        return sf_err_set(err, "%s/meta.txt: write error", v->dir);
    return 0;
}
