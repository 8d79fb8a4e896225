/* chip_vec.c — the vector writer (see chip_vec.h; the format is docs/vectors.md).
 *
 * The fields of a line and their order are vectors/sf_vec.c's (sf_vec_chip_ports), which
 * also writes them (sf_vec_put_line): every 1-bit port one digit (0, 1 or x) so that
 * "don't care" is marked per signal with $readmemh's own x digit; tuser and tdata as hex
 * digits, most significant first. */
#include "chip_vec.h"

#include <errno.h>
#include <string.h>
#include <sys/stat.h>

static FILE *open_in(const char *dir, const char *name, sf_err *err)
{
    char path[4096];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    FILE *f = fopen(path, "w");
    if (!f)
        sf_err_set(err, "%s: cannot create: %s", path, strerror(errno));
    return f;
}

int chip_vec_open(chip_vec *v, const char *dir, int w, int round, int mul_levels, int out_depth, int tag_w,
                  int pass_w, sf_err *err)
{
    memset(v, 0, sizeof *v);
    v->flip_beat = -1;
    if (strlen(dir) >= sizeof v->dir)
        return sf_err_set(err, "%s: path too long", dir);
    if (tag_w < 1 || tag_w > 16 || pass_w < 0 || 3 + tag_w + pass_w > SF_TUSER_MAX_BITS)
        return sf_err_set(err, "%s: TAG_W %d PASS_W %d: TAG_W must be 1..16 and 3 + TAG_W + PASS_W at most %d", dir,
                          tag_w, pass_w, SF_TUSER_MAX_BITS);
    if (sf_chip_cyc_init(&v->cm, (sf_chip_cfg){w, round}, mul_levels, out_depth, tag_w, err))
        return -1;
    if (mkdir(dir, 0777) && errno != EEXIST)
        return sf_err_set(err, "%s: cannot create directory: %s", dir, strerror(errno));
    snprintf(v->dir, sizeof v->dir, "%s", dir);
    v->w = w;
    v->round = round;
    v->mul_levels = mul_levels;
    v->out_depth = out_depth;
    v->tag_w = tag_w;
    v->pass_w = pass_w;
    int tu = 3 + tag_w + pass_w;
    v->tumask = tu >= 64 ? ~0ull : (1ull << tu) - 1;
    v->nin = sf_vec_chip_ports(0, w, tag_w, pass_w, v->pin);
    v->nout = sf_vec_chip_ports(1, w, tag_w, pass_w, v->pout);
    if (!(v->fin = open_in(dir, "in.hex", err)))
        return -1;
    if (!(v->fexp = open_in(dir, "exp.hex", err))) {
        fclose(v->fin);
        return -1;
    }
    fprintf(v->fin, "// semiframe chip vectors (docs/vectors.md): inputs, one cycle a line; fields: meta.txt IN\n//");
    fprintf(v->fexp, "// semiframe chip vectors (docs/vectors.md): expected outputs, x = don't care; fields: meta.txt "
                     "OUT\n//");
    for (int i = 0; i < v->nin; i++)
        fprintf(v->fin, " %s", v->pin[i].name);
    for (int i = 0; i < v->nout; i++)
        fprintf(v->fexp, " %s", v->pout[i].name);
    fputc('\n', v->fin);
    fputc('\n', v->fexp);
    return 0;
}

static sf_vec_val bit(int b) { return (sf_vec_val){{(uint64_t)(b != 0), 0}, 0}; }
static sf_vec_val word(uint64_t u) { return (sf_vec_val){{u, 0}, 0}; }
static const sf_vec_val DONT_CARE = {{0, 0}, ~0u};

int chip_vec_cycle(chip_vec *v, const sf_chip_in *in, int x_a_lane0, sf_chip_out *out, sf_err *err)
{
    sf_chip_in inm = *in; /* tuser as wide as the chip's ports: what the model sees too */
    inm.a.user &= v->tumask;
    inm.b.user &= v->tumask;
    /* in.hex, in the order of sf_vec_chip_ports */
    sf_vec_val iv[10] = {bit(inm.rst),      bit(inm.a_valid),     bit(inm.a.last),
                         bit(inm.b_valid),  bit(inm.b.last),      bit(inm.m_ready),
                         word(inm.a.user),  word(inm.b.user),     sf_vec_tdata(inm.a.px, v->w),
                         sf_vec_tdata(inm.b.px, v->w)};
    if (x_a_lane0)
        iv[8].xd = 1u; /* the canary: the low digit of a's tdata (lane R's low nibble) */
    sf_vec_put_line(v->fin, v->pin, v->nin, iv);

    sf_chip_cyc_eval(&v->cm, &inm, out);
    sf_vec_val ev[9];
    for (int i = 0; i < 9; i++)
        ev[i] = DONT_CARE;
    if (v->reset_seen || inm.rst) {
        /* Before any reset nothing is defined (the model's zeros are its choice). */
        ev[0] = bit(out->a_ready);
        ev[1] = bit(out->b_ready);
        ev[2] = bit(out->m_valid);
        if (out->m_valid) { /* tuser, tlast, tdata undefined without tvalid */
            sf_chip_beat m = out->m;
            if (v->offers == v->flip_beat)
                m.px[0] ^= 1u; /* the canary: one wrong expected bit */
            ev[3] = bit(m.last);
            ev[7] = word(m.user & v->tumask);
            ev[8] = sf_vec_tdata(m.px, v->w);
            v->offers++;
            v->beats_out += inm.m_ready != 0;
        }
        if (v->reset_seen) { /* sticky flags are undefined until the first reset edge */
            ev[4] = bit(out->stat_sat);
            ev[5] = bit(out->stat_sync_err);
            ev[6] = bit(out->stat_drop);
        }
        v->checked_lines++;
    }
    sf_vec_put_line(v->fexp, v->pout, v->nout, ev);

    sf_chip_cyc_step(&v->cm, &inm);
    if (inm.rst)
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
    fprintf(m, "KIND chip\nW %d\nROUND %d\nMUL_LEVELS %d\nOUT_DEPTH %d\nTAG_W %d\nPASS_W %d\nCYCLES %ld\nBEATS_OUT %ld\n",
            v->w, v->round, v->mul_levels, v->out_depth, v->tag_w, v->pass_w, v->cycles, v->beats_out);
    sf_vec_write_timing(m, &SF_VEC_TIMING_DEFAULT);
    sf_vec_write_list(m, "IN", v->pin, v->nin);
    sf_vec_write_list(m, "OUT", v->pout, v->nout);
    if (fclose(m))
        return sf_err_set(err, "%s/meta.txt: write error", v->dir);
    return 0;
}
