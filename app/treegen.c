/* treegen.c — `semiframe treegen`: write the Verilog-2005 netlist of the chip tree for
 * a block grid and keep-mask (cmodel/sf_netlist.h; docs/tree.md, "The RTL tree"). */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sf_arith.h"
#include "sf_chip.h"
#include "sf_kd.h"
#include "sf_netlist.h"
#include "sf_opt.h"

static struct {
    const char *grid, *keep, *module, *out;
    int w, round, mul_levels, mul_dsp, checked, check_frame, info, key;
} o = {.module = "sf_tree", .w = SF_W_DEFAULT, .round = SF_ROUND_DEFAULT, .mul_levels = 1, .check_frame = 1};

static const sf_opt opts[] = {
    {"grid", 0, SF_OPT_STR, &o.grid, "G", "block grid, e.g. 2x3x5 (a lone N means Nx1x1); required", 0, 0, NULL},
    {"keep", 0, SF_OPT_STR, &o.keep, "MASK", "culled tree: one 0/1 per block in block-id order, or @FILE (all)", 0, 0,
     NULL},
    {"module", 0, SF_OPT_STR, &o.module, "NAME", "module name (sf_tree)", 0, 0, NULL},
    {"w", 0, SF_OPT_INT, &o.w, "W", "default of parameter W (the chip's, 16)", SF_W_MIN, SF_W_MAX, NULL},
    {"round", 0, SF_OPT_INT, &o.round, "R", "default of parameter ROUND (1)", 0, 1, NULL},
    {"mul-levels", 0, SF_OPT_INT, &o.mul_levels, "L", "default of parameter MUL_LEVELS of every sf_comp (1)", 1, 8,
     NULL},
    {"mul-dsp", 0, SF_OPT_INT, &o.mul_dsp, "D", "default of parameter MUL_DSP of every sf_comp (0)", 0, 1, NULL},
    {"checked", 0, SF_OPT_FLAG, &o.checked, NULL,
     "every chip as sf_comp_checked: the chip with AXI4-Stream protocol monitors\n"
     "on its three ports (rtl/sf_comp_checked.v), for test benches", 0, 0, NULL},
    {"check-frame", 0, SF_OPT_INT, &o.check_frame, "F",
     "with --checked: 1 = also check framing (default), 0 = not (for benches\nthat break framing on purpose)", 0, 1,
     NULL},
    {"out", 'o', SF_OPT_STR, &o.out, "FILE", "write there instead of standard output", 0, 0, NULL},
    {"info", 0, SF_OPT_FLAG, &o.info, NULL, "print the topology (leaves, chips, depth, per-chip axis) instead", 0, 0,
     NULL},
    {"key", 0, SF_OPT_FLAG, &o.key, NULL, "print the build key (grid, mask hash, W, ROUND, options) and exit", 0, 0,
     NULL},
    {0},
};

static const sf_cmd cmd = {"treegen", "--grid GXxGYxGZ [options]",
                           "Write the Verilog-2005 netlist of the compositing tree for a block grid.\n", opts, 0, 0,
                           "Ports: clk rst, the leaf streams s_axis_{tdata,tvalid,tready,tuser,tlast} (leaf i at\n"
                           "slot i; a leaf's SOF tuser carries the frame's mode, tag and the front bits of its\n"
                           "path), the root stream m_axis_*, the status flags (OR over the chips and per\n"
                           "chip). See docs/tree.md.\n", NULL};

static int is_identifier(const char *s)
{
    for (const char *p = s; *p; p++)
        if (!((*p >= 'a' && *p <= 'z') || (*p >= 'A' && *p <= 'Z') || *p == '_' || (p != s && *p >= '0' && *p <= '9')))
            return 0;
    return *s != 0;
}

/* The build key: topology, parameters, options (tb/tree_build.sh's cache key). */
static void make_key(const int grid[3], const unsigned char *keep, char *buf, size_t len)
{
    char kbuf[64];
    sf_kd_key(grid, keep, kbuf, sizeof kbuf);
    int n = snprintf(buf, len, "%s-w%d-r%d", kbuf, o.w, o.round);
    if (o.mul_levels != 1)
        n += snprintf(buf + n, len - (size_t)n, "-m%d", o.mul_levels);
    if (o.mul_dsp)
        n += snprintf(buf + n, len - (size_t)n, "-dsp");
    if (o.checked)
        snprintf(buf + n, len - (size_t)n, o.check_frame ? "-chk" : "-chk-noframe");
}

static int write_output(const sf_kd *kd, const char *key, const char *kbuf, int have_mask)
{
    /* The command line that regenerates this file, without machine paths; a mask (maybe
     * thousands of characters) is named by its key. */
    char cmdline[512], keep_s[128] = "";
    if (have_mask)
        snprintf(keep_s, sizeof keep_s, " --keep <mask of key %s>", kbuf);
    snprintf(cmdline, sizeof cmdline,
             "semiframe treegen --grid %dx%dx%d%s --module %s --w %d --round %d --mul-levels %d --mul-dsp %d%s",
             kd->grid[0], kd->grid[1], kd->grid[2], keep_s, o.module, o.w, o.round, o.mul_levels, o.mul_dsp,
             o.checked ? (o.check_frame ? " --checked" : " --checked --check-frame 0") : "");
    FILE *fp = o.out ? fopen(o.out, "w") : stdout;
    sf_err err;
    if (!fp) {
        sf_err_set(&err, "%s: cannot create: %s", o.out, strerror(errno));
        return sf_opt_fail(&cmd, &err);
    }
    sf_netlist_opts no = {o.module, o.w, o.round, o.mul_levels, o.mul_dsp, SF_TAG_W_DEFAULT,
                          o.checked ? (o.check_frame ? 1 : 2) : 0, cmdline};
    if (o.info)
        sf_netlist_info(fp, kd, key, SF_TAG_W_DEFAULT);
    else
        sf_netlist_write(fp, kd, &no);
    int bad = ferror(fp) | (o.out ? fclose(fp) != 0 : fflush(fp) != 0);
    if (bad) {
        sf_err_set(&err, "%s: write failed", o.out ? o.out : "standard output");
        return sf_opt_fail(&cmd, &err);
    }
    return SF_EXIT_OK;
}

int main(int argc, char **argv)
{
    const char *args[argc > 0 ? argc : 1];
    int nargs, rc = sf_opt_parse(&cmd, argc, argv, args, &nargs);
    if (rc)
        return sf_opt_exit(rc);
    if (!o.grid)
        return sf_opt_usage_error(&cmd, "--grid is required (--help)");
    if (!o.check_frame && !o.checked)
        return sf_opt_usage_error(&cmd, "--check-frame 0 needs --checked (plain chips have no monitors)");
    if (!is_identifier(o.module))
        return sf_opt_usage_error(&cmd, "--module '%s': not a Verilog identifier", o.module);
    sf_err err;
    int grid[3], have_mask;
    if (sf_kd_parse_grid(o.grid, grid, &err))
        return sf_opt_usage_error(&cmd, "--grid: %s", err.msg);
    int nb = grid[0] * grid[1] * grid[2];
    unsigned char *keep = malloc((size_t)nb);
    if (!keep || sf_kd_parse_keep(o.keep, nb, keep, &have_mask, &err)) {
        if (!keep)
            sf_err_set(&err, "--keep: out of memory");
        free(keep);
        return sf_opt_fail(&cmd, &err);
    }
    sf_kd kd;
    if (sf_kd_build(&kd, grid, have_mask ? keep : NULL, &err)) {
        free(keep);
        return sf_opt_fail(&cmd, &err);
    }
    char key[128], kbuf[64];
    make_key(grid, have_mask ? keep : NULL, key, sizeof key);
    sf_kd_key(grid, have_mask ? keep : NULL, kbuf, sizeof kbuf);
    if (o.key)
        printf("%s\n", key);
    else
        rc = write_output(&kd, key, kbuf, have_mask);
    sf_kd_free(&kd);
    free(keep);
    return rc;
}
