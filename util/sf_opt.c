/* sf_opt.c — the table-driven command-line parser (see sf_opt.h). */
#include "sf_opt.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

#include "sf_version.h"

const char sf_opt_program[] = "semiframe";

static const sf_opt help_opt = {"help", 'h', SF_OPT_FLAG, NULL, NULL, "this text", 0, 0, NULL};
static const sf_opt version_opt = {"version", 0, SF_OPT_FLAG, NULL, NULL, "print the version and exit", 0, 0, NULL};

static void head(const sf_opt *o, char *buf, size_t len)
{
    int n = 0;
    if (o->key)
        n = snprintf(buf, len, "-%c, ", o->key);
    else
        n = snprintf(buf, len, "    ");
    snprintf(buf + n, len - (size_t)n, "--%s%s%s", o->name, o->arg ? " " : "", o->arg ? o->arg : "");
}

static void print_opt(FILE *fp, const sf_opt *o)
{
    char h[128];
    head(o, h, sizeof h);
    const char *text = o->help ? o->help : "";
    const char *nl = strchr(text, '\n');
    int first = nl ? (int)(nl - text) : (int)strlen(text);
    if (strlen(h) <= 24)
        fprintf(fp, "  %-24s  %.*s\n", h, first, text);
    else
        fprintf(fp, "  %s\n  %-24s  %.*s\n", h, "", first, text);
    while (nl) { /* continuation lines, indented under the first */
        text = nl + 1;
        nl = strchr(text, '\n');
        int k = nl ? (int)(nl - text) : (int)strlen(text);
        fprintf(fp, "  %-24s  %.*s\n", "", k, text);
    }
}

/* "semiframe NAME", or a bench's own program name. */
static void prog(const sf_cmd *cmd, char *buf, size_t len)
{
    if (cmd->program)
        snprintf(buf, len, "%s", cmd->program);
    else
        snprintf(buf, len, "%s %s", sf_opt_program, cmd->name);
}

void sf_opt_usage(const sf_cmd *cmd, FILE *fp)
{
    char p[128];
    prog(cmd, p, sizeof p);
    fprintf(fp, "usage: %s %s\n", p, cmd->synopsis ? cmd->synopsis : "[options]");
    if (cmd->about)
        fprintf(fp, "%s", cmd->about);
    fprintf(fp, "\noptions:\n");
    for (const sf_opt *o = cmd->opts; o && o->kind != SF_OPT_END; o++)
        print_opt(fp, o);
    print_opt(fp, &help_opt);
    print_opt(fp, &version_opt);
    if (cmd->more)
        fprintf(fp, "\n%s", cmd->more);
}

int sf_opt_usage_error(const sf_cmd *cmd, const char *fmt, ...)
{
    va_list ap;
    char p[128];
    prog(cmd, p, sizeof p);
    va_start(ap, fmt);
    fprintf(stderr, "%s: ", p);
    vfprintf(stderr, fmt, ap);
    fputc('\n', stderr);
    va_end(ap);
    return SF_EXIT_USAGE;
}

int sf_opt_fail(const sf_cmd *cmd, const sf_err *err)
{
    char p[128];
    prog(cmd, p, sizeof p);
    fprintf(stderr, "%s: %s\n", p, err && err->msg[0] ? err->msg : "failed");
    return SF_EXIT_FAIL;
}

void sf_opt_warn(const sf_cmd *cmd, const char *msg)
{
    char p[128];
    prog(cmd, p, sizeof p);
    fprintf(stderr, "%s: warning: %s\n", p, msg);
}

static int parse_integer(const char *s, double lo, double hi, long *out)
{
    if (!*s)
        return -1;
    char *end;
    errno = 0;
    int base = (s[0] == '0' && (s[1] == 'x' || s[1] == 'X')) ? 16 : 10;
    long v = strtol(s, &end, base);
    if (*end || errno || end == s || (double)v < lo || (double)v > hi)
        return -1;
    *out = v;
    return 0;
}

/* Store value into o's destination; fails with a usage message naming the option. */
static int store(const sf_cmd *cmd, const sf_opt *o, const char *value)
{
    sf_err err = {{0}};
    long l = 0;
    switch (o->kind) {
    case SF_OPT_FLAG:
        *(int *)o->dst = 1;
        return 0;
    case SF_OPT_STR:
        *(const char **)o->dst = value;
        return 0;
    case SF_OPT_INT:
    case SF_OPT_LONG:
        if (parse_integer(value, o->lo, o->hi, &l))
            return sf_opt_usage_error(cmd, "--%s: expected an integer in [%.0f, %.0f], got '%s'", o->name, o->lo,
                                      o->hi, value);
        if (o->kind == SF_OPT_INT)
            *(int *)o->dst = (int)l;
        else
            *(long *)o->dst = l;
        return 0;
    case SF_OPT_DOUBLE: {
        char *end;
        errno = 0;
        double d = strtod(value, &end);
        if (!*value || *end || errno || !isfinite(d) || d < o->lo || d > o->hi)
            return sf_opt_usage_error(cmd, "--%s: expected a number in [%g, %g], got '%s'", o->name, o->lo, o->hi,
                                      value);
        *(double *)o->dst = d;
        return 0;
    }
    case SF_OPT_LIST: {
        sf_opt_list *li = o->dst;
        if (li->n >= SF_OPT_LIST_MAX)
            return sf_opt_usage_error(cmd, "--%s: given more than %d times", o->name, SF_OPT_LIST_MAX);
        li->v[li->n++] = value;
        return 0;
    }
    case SF_OPT_CALL:
    case SF_OPT_CALL0:
        if (o->call(o->dst, value, &err))
            return sf_opt_usage_error(cmd, "--%s: %s", o->name, err.msg[0] ? err.msg : "bad value");
        return 0;
    case SF_OPT_END:
        break;
    }
    return sf_opt_usage_error(cmd, "--%s: internal error (option kind)", o->name);
}

static int takes_value(const sf_opt *o) { return o->kind != SF_OPT_FLAG && o->kind != SF_OPT_CALL0; }

/* 1 = help, 2 = version, 0 = neither. */
static int builtin(const char *name) { return !strcmp(name, "help") ? 1 : !strcmp(name, "version") ? 2 : 0; }

static int finish_builtin(const sf_cmd *cmd, int which)
{
    if (which == 1)
        sf_opt_usage(cmd, stdout);
    else
        printf("%s %s\n", sf_opt_program, sf_version());
    return -1;
}

static const sf_opt *find_long(const sf_cmd *cmd, const char *name, size_t len)
{
    for (const sf_opt *o = cmd->opts; o && o->kind != SF_OPT_END; o++)
        if (strlen(o->name) == len && !strncmp(o->name, name, len))
            return o;
    return NULL;
}

static const sf_opt *find_short(const sf_cmd *cmd, char k)
{
    for (const sf_opt *o = cmd->opts; o && o->kind != SF_OPT_END; o++)
        if (o->key == k)
            return o;
    return NULL;
}

/* One "--name[=value]" at argv[*i]. */
static int parse_long_opt(const sf_cmd *cmd, int argc, char **argv, int *i)
{
    const char *a = argv[*i] + 2;
    const char *eq = strchr(a, '=');
    size_t len = eq ? (size_t)(eq - a) : strlen(a);
    const sf_opt *o = find_long(cmd, a, len);
    if (!o) {
        char name[64];
        snprintf(name, sizeof name, "%.*s", (int)(len < 60 ? len : 60), a);
        int b = builtin(name);
        if (b && !eq)
            return finish_builtin(cmd, b);
        return sf_opt_usage_error(cmd, "unknown option '--%s' (--help lists them)", name);
    }
    if (!takes_value(o)) {
        if (eq)
            return sf_opt_usage_error(cmd, "--%s takes no value (got '%s')", o->name, eq + 1);
        return store(cmd, o, NULL);
    }
    if (eq)
        return store(cmd, o, eq + 1);
    if (*i + 1 >= argc)
        return sf_opt_usage_error(cmd, "--%s: missing value (%s)", o->name, o->arg ? o->arg : "a value");
    return store(cmd, o, argv[++*i]);
}

/* One "-k[VALUE]" or "-abc" (flags) at argv[*i]. */
static int parse_short_opt(const sf_cmd *cmd, int argc, char **argv, int *i)
{
    for (const char *p = argv[*i] + 1; *p; p++) {
        const sf_opt *o = find_short(cmd, *p);
        if (!o) {
            if (*p == 'h')
                return finish_builtin(cmd, 1);
            return sf_opt_usage_error(cmd, "unknown option '-%c' (--help lists them)", *p);
        }
        if (!takes_value(o)) {
            int rc = store(cmd, o, NULL);
            if (rc)
                return rc;
            continue;
        }
        if (p[1])
            return store(cmd, o, p + 1);
        if (*i + 1 >= argc)
            return sf_opt_usage_error(cmd, "-%c: missing value (%s)", *p, o->arg ? o->arg : "a value");
        return store(cmd, o, argv[++*i]);
    }
    return 0;
}

int sf_opt_parse(const sf_cmd *cmd, int argc, char **argv, const char **args, int *nargs)
{
    *nargs = 0;
    int only_args = 0;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        int rc = 0;
        if (only_args || a[0] != '-' || !a[1])
            args[(*nargs)++] = a; /* "-" alone is an argument (stdin, by convention) */
        else if (!strcmp(a, "--"))
            only_args = 1;
        else if (a[1] == '-')
            rc = parse_long_opt(cmd, argc, argv, &i);
        else
            rc = parse_short_opt(cmd, argc, argv, &i);
        if (rc)
            return rc;
    }
    if (*nargs < cmd->min_args)
        return sf_opt_usage_error(cmd, "missing argument (usage: %s)", cmd->synopsis ? cmd->synopsis : "");
    if (cmd->max_args >= 0 && *nargs > cmd->max_args)
        return sf_opt_usage_error(cmd, "unexpected argument '%s' (usage: %s)", args[cmd->max_args],
                                  cmd->synopsis ? cmd->synopsis : "");
    return 0;
}
