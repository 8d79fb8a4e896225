/* sf_gtkw.c — writing the GTKWave save file of a tree wave dump (see sf_gtkw.h).
 *
 * Trace flags are GTKWave's (analyzer.h): 0x22 = hex right-justified, 0x28 = binary
 * right-justified, 0x800200 / 0x1000200 = group
 * begin / end, with 0x400000 (closed) added for a group that starts folded. A lane is
 * a vector built from bits of a bus: "#{name} (i)bus (i+1)bus ...", where (i) counts
 * from the bus's most significant bit. Names are Verilator's: TOP.<port> for the
 * tree's ports, TOP.sf_tree.u_chip<c>.<port> inside. */
#include "sf_gtkw.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#define F_HEX "@22\n"
#define F_BIN "@28\n"

static void group_begin(FILE *fp, const char *name, int closed)
{
    fprintf(fp, "@%x\n-%s\n", 0x800200 | (closed ? 0x400000 : 0), name);
}
static void group_end(FILE *fp, const char *name, int closed)
{
    fprintf(fp, "@%x\n-%s\n", 0x1000200 | (closed ? 0x400000 : 0), name);
}

/* Bits [lsb, lsb+n) of bus (width bits, declared [width-1:0]) as a vector called name. */
static void bits(FILE *fp, const char *name, const char *bus, int width, int lsb, int n)
{
    fprintf(fp, "#{%s[%d:0]}", name, n - 1);
    for (int b = lsb + n - 1; b >= lsb; b--)
        fprintf(fp, " (%d)%s[%d:0]", width - 1 - b, bus, width - 1);
    fprintf(fp, "\n");
}

/* One stream port (prefix like "TOP.sf_tree.u_chip3.s_axis_a_", tu tuser bits):
 * handshakes and framing, then the lanes, most significant (T or Z) last. */
static void stream(FILE *fp, const char *prefix, int tu, const sf_gtkw_view *v)
{
    char bus[200], name[200];
    fprintf(fp, F_BIN "%stvalid\n%stready\n%stlast\n", prefix, prefix, prefix);
    snprintf(bus, sizeof bus, "%stuser", prefix);
    snprintf(name, sizeof name, "%ssof", prefix);
    bits(fp, name, bus, tu, 0, 1);
    snprintf(bus, sizeof bus, "%stdata", prefix);
    fprintf(fp, F_HEX);
    static const char *lane[2][4] = {{"R", "G", "B", "T"}, {"R", "G", "B", "Z"}};
    for (int l = 0; l < 4; l++) {
        snprintf(name, sizeof name, "%s%s", prefix, lane[v->mode == SF_MODE_Z][l]);
        bits(fp, name, bus, 4 * v->w, l * v->w, v->w);
    }
}

/* A chip's SOF fields, read from its input a's tuser (tu bits). */
static void header(FILE *fp, const char *prefix, int tu, int tag_w)
{
    char bus[200], name[200];
    snprintf(bus, sizeof bus, "%stuser", prefix);
    static const char *fields[] = {"sof", "zmode", "b_front"};
    fprintf(fp, F_BIN);
    for (int b = 0; b < 3; b++) {
        snprintf(name, sizeof name, "%s%s", prefix, fields[b]);
        bits(fp, name, bus, tu, b, 1);
    }
    fprintf(fp, F_HEX);
    snprintf(name, sizeof name, "%stag", prefix);
    bits(fp, name, bus, tu, 3, tag_w);
    if (tu > 3 + tag_w) {
        snprintf(name, sizeof name, "%spath", prefix);
        bits(fp, name, bus, tu, 3 + tag_w, tu - 3 - tag_w);
    }
}

double sf_gtkw_zoom(double clocks)
{
    /* Calibrated on GTKWave 3.3 with the [size] and [signals_width] below: at zoom z
     * the wave area spans 2^(2-z) dump time units, two to a clock. */
    return 2.0 - log2(2.0 * clocks);
}

static void settings(FILE *fp, const char *path, const sf_gtkw_view *v)
{
    int clocks = 24 * 16 / v->w;
    fprintf(fp, "[*] GTKWave save file written by semiframe sim (scene/sf_gtkw.c)\n");
    fprintf(fp, "[*] %s\n", v->title);
    fprintf(fp, "[*] lanes R, G, B and %s of each stream split from its tdata, %d bits each, hex\n",
            v->mode == SF_MODE_Z ? "Z" : "T", v->w);
    fprintf(fp, "[dumpfile] \"%s\"\n", v->dumpfile);
    fprintf(fp, "[savefile] \"%s\"\n", path);
    if (v->t_view >= 0)
        fprintf(fp, "[timestart] %lld\n", v->t_view);
    fprintf(fp, "[size] 1400 960\n[pos] -1 -1\n");
    fprintf(fp, "*%.6f %lld -1 -1 -1 -1 -1 -1 -1 -1 -1 -1 -1 -1 -1 -1 -1 -1 -1 -1 -1 -1 -1 -1 -1 -1 -1 -1\n",
            sf_gtkw_zoom(clocks < 16 ? 16 : clocks), v->t_marker >= 0 ? v->t_marker : -1);
    fprintf(fp, "[sst_width] 1\n[signals_width] 260\n[sst_expanded] 0\n[sst_vpaned_height] 200\n");
}

static int chip_tu(const sf_kd *kd, int c, int tag_w) { return 3 + tag_w + kd->node[kd->chip_node[c]].depth; }

static void chip_groups(FILE *fp, const sf_kd *kd, const sf_gtkw_view *v)
{
    const sf_kd_node *leaf = &kd->node[kd->leaf_node[v->leaf]];
    const sf_kd_node *cn = &kd->node[leaf->parent];
    int c = cn->chip, tu = chip_tu(kd, c, v->tag_w), side = cn->high == kd->leaf_node[v->leaf];
    char name[200], pre[160];
    snprintf(name, sizeof name, "Leaf %d (block %d) -> chip %d input %c", leaf->leaf_index, leaf->block, c,
             side ? 'b' : 'a');
    group_begin(fp, name, 0);
    snprintf(pre, sizeof pre, "TOP.sf_tree.u_chip%d.s_axis_%c_", c, side ? 'b' : 'a');
    stream(fp, pre, tu, v);
    group_end(fp, name, 0);

    const sf_kd_node *other = &kd->node[side ? cn->low : cn->high];
    snprintf(name, sizeof name, "Chip %d input %c, from %s %d", c, side ? 'a' : 'b', other->leaf ? "leaf" : "chip",
             other->leaf ? other->leaf_index : other->chip);
    group_begin(fp, name, 1);
    snprintf(pre, sizeof pre, "TOP.sf_tree.u_chip%d.s_axis_%c_", c, side ? 'a' : 'b');
    stream(fp, pre, tu, v);
    group_end(fp, name, 1);

    snprintf(name, sizeof name, "Chip %d output (split %c, depth %d)", c, "xyz"[cn->axis], cn->depth);
    group_begin(fp, name, 0);
    snprintf(pre, sizeof pre, "TOP.sf_tree.u_chip%d.m_axis_", c);
    stream(fp, pre, tu, v);
    group_end(fp, name, 0);

    if (c != 0) {
        snprintf(name, sizeof name, "Root: chip 0 (split %c) output, depth %d tree", "xyz"[kd->node[kd->chip_node[0]].axis],
                 kd->depth);
        group_begin(fp, name, 0);
        stream(fp, "TOP.m_axis_", 3 + v->tag_w, v);
        group_end(fp, name, 0);
    }
    snprintf(name, sizeof name, "Chip %d frame header (input a's SOF tuser)", c);
    group_begin(fp, name, 1);
    snprintf(pre, sizeof pre, "TOP.sf_tree.u_chip%d.s_axis_a_", c);
    header(fp, pre, tu, v->tag_w);
    group_end(fp, name, 1);
}

int sf_gtkw_write(const char *path, const sf_kd *kd, const sf_gtkw_view *v, sf_err *err)
{
    if (kd->nchips > 0 && (v->leaf < 0 || v->leaf >= kd->nleaves))
        return sf_err_set(err, "%s: leaf %d: the tree has leaves 0..%d", path, v->leaf, kd->nleaves - 1);
    FILE *fp = fopen(path, "w");
    if (!fp)
        return sf_err_set(err, "%s: cannot create: %s", path, strerror(errno));
    int nc = kd->nchips;
    settings(fp, path, v);
    fprintf(fp, F_BIN "TOP.clk\nTOP.rst\n");
    if (nc == 0) {
        group_begin(fp, "Leaf 0 = root (one block, no chip)", 0);
        stream(fp, "TOP.s_axis_", 3 + v->tag_w, v);
        group_end(fp, "Leaf 0 = root (one block, no chip)", 0);
    } else {
        chip_groups(fp, kd, v);
    }
    group_begin(fp, "Status flags (sticky; per chip: bit c = chip c)", 1);
    fprintf(fp, F_BIN "TOP.stat_sat\nTOP.stat_sync_err\nTOP.stat_drop\n");
    if (nc > 0)
        fprintf(fp, "TOP.node_stat_sat[%d:0]\nTOP.node_stat_sync_err[%d:0]\nTOP.node_stat_drop[%d:0]\n", nc - 1, nc - 1,
                nc - 1);
    group_end(fp, "Status flags (sticky; per chip: bit c = chip c)", 1);
    if (fclose(fp))
        return sf_err_set(err, "%s: write failed", path);
    return 0;
}
