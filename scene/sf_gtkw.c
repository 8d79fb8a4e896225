/* sf_gtkw.c — writing the GTKWave save file of a tree wave dump (see sf_gtkw.h).
 *
 * Trace flags are GTKWave's (analyzer.h): 0x22 = hex right-justified, 0x28 =
 * binary right-justified, 0x800200 / 0x1000200 = group begin / end (a blank
 * trace carrying the group's name). Names are Verilator's: TOP.<port> for the
 * tree's ports, TOP.sf_tree.u_chip<c>.<port> inside. */
#include "sf_gtkw.h"

#include <errno.h>
#include <stdio.h>
#include <string.h>

#define F_HEX "@22\n"
#define F_BIN "@28\n"

static void group_begin(FILE *fp, const char *name) { fprintf(fp, "@800200\n-%s\n", name); }
static void group_end(FILE *fp, const char *name) { fprintf(fp, "@1000200\n-%s\n", name); }

/* One stream port (prefix like "TOP.sf_tree.u_chip3.s_axis_a_"): handshakes, then data. */
static void stream(FILE *fp, const char *prefix, int dw)
{
    fprintf(fp, F_BIN "%stvalid\n%stready\n%stuser\n%stlast\n", prefix, prefix, prefix, prefix);
    fprintf(fp, F_HEX "%stdata[%d:0]\n", prefix, dw - 1);
}

int sf_gtkw_write(const char *path, const char *dumpfile, const sf_kd *kd, int w, const char *title, sf_err *err)
{
    FILE *fp = fopen(path, "w");
    if (!fp)
        return sf_err_set(err, "%s: cannot create: %s", path, strerror(errno));
    int dw = 4 * w, nc = kd->nchips;
    fprintf(fp, "[*] GTKWave save file written by semiframe sim (scene/sf_gtkw.c)\n");
    fprintf(fp, "[*] %s\n", title);
    fprintf(fp, "[*] tdata lanes, most significant first: A (T or Z) | B | G | R, %d bits each\n", w);
    fprintf(fp, "[dumpfile] \"%s\"\n", dumpfile);
    fprintf(fp, "[savefile] \"%s\"\n", path);
    fprintf(fp, "[size] 1600 900\n[pos] -1 -1\n[sst_width] 240\n[signals_width] 340\n[sst_expanded] 1\n");
    fprintf(fp, F_BIN "TOP.clk\nTOP.rst\n");
    char name[160], pre[160];
    if (nc == 0) {
        group_begin(fp, "Leaf 0 = root (one block, no chip)");
        stream(fp, "TOP.s_axis_", dw);
        group_end(fp, "Leaf 0 = root (one block, no chip)");
    } else {
        /* the last chip in preorder has two leaves below it */
        const sf_kd_node *lc = &kd->node[kd->chip_node[nc - 1]];
        const sf_kd_node *leaf = &kd->node[lc->low];
        snprintf(name, sizeof name, "Leaf %d (block %d) -> chip %d input a", leaf->leaf_index, leaf->block, nc - 1);
        group_begin(fp, name);
        snprintf(pre, sizeof pre, "TOP.sf_tree.u_chip%d.s_axis_a_", nc - 1);
        stream(fp, pre, dw);
        group_end(fp, name);

        /* a node: the root's low child if it is a chip, else the root */
        int c = 0;
        const sf_kd_node *root = &kd->node[kd->chip_node[0]];
        if (!kd->node[root->low].leaf)
            c = kd->node[root->low].chip;
        const sf_kd_node *nd = &kd->node[kd->chip_node[c]];
        snprintf(name, sizeof name, "Node: chip %d (split %c, depth %d)", c, "xyz"[nd->axis], nd->depth);
        group_begin(fp, name);
        snprintf(pre, sizeof pre, "TOP.sf_tree.u_chip%d.", c);
        fprintf(fp, F_BIN "%scfg_zmode\n%scfg_b_front\n", pre, pre);
        fprintf(fp, "@200\n-input a (low child)\n");
        snprintf(pre, sizeof pre, "TOP.sf_tree.u_chip%d.s_axis_a_", c);
        stream(fp, pre, dw);
        fprintf(fp, "@200\n-input b (high child)\n");
        snprintf(pre, sizeof pre, "TOP.sf_tree.u_chip%d.s_axis_b_", c);
        stream(fp, pre, dw);
        fprintf(fp, "@200\n-output\n");
        snprintf(pre, sizeof pre, "TOP.sf_tree.u_chip%d.m_axis_", c);
        stream(fp, pre, dw);
        group_end(fp, name);
    }
    snprintf(name, sizeof name, "Root output (chip 0, depth %d tree)", kd->depth);
    group_begin(fp, name);
    stream(fp, "TOP.m_axis_", dw);
    group_end(fp, name);

    group_begin(fp, "Status flags");
    fprintf(fp, F_BIN "TOP.stat_sat\nTOP.stat_sync_err\n");
    if (nc > 0)
        fprintf(fp, F_BIN "TOP.node_stat_sat[%d:0]\nTOP.node_stat_sync_err[%d:0]\n", nc - 1, nc - 1);
    group_end(fp, "Status flags");

    group_begin(fp, "Configuration");
    fprintf(fp, F_BIN "TOP.cfg_zmode\nTOP.persp_en\nTOP.view_sign[2:0]\n");
    if (nc > 0)
        fprintf(fp, F_BIN "TOP.node_front[%d:0]\n", nc - 1);
    group_end(fp, "Configuration");
    if (fclose(fp))
        return sf_err_set(err, "%s: write failed", path);
    return 0;
}
