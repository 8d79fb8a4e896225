/* sf_opt.h — the one command-line parser of every semiframe program and bench.
 *
 * A program describes its options in a table (sf_opt, ended by a zeroed entry) and
 * its usage in an sf_cmd; sf_opt_parse does the rest the same way everywhere:
 *   --name VALUE, --name=VALUE, -k VALUE, -kVALUE, flags, "--" ends the options,
 *   -h/--help (the usage on stdout), --version ("semiframe VERSION" on stdout);
 *   numbers are whole (integers) or finite (doubles) and inside their range;
 *   any problem is one line on stderr, "semiframe CMD: --name: problem".
 * Exit codes, the same in every program (sf_exit):
 *   0 success, 1 a runtime or input error (a bad file, a failed check), 2 a usage error
 *   (an unknown option, a bad value, a wrong number of arguments).
 */
#ifndef SF_OPT_H
#define SF_OPT_H

#include <stdio.h>

#include "sf_err.h"

enum sf_exit { SF_EXIT_OK = 0, SF_EXIT_FAIL = 1, SF_EXIT_USAGE = 2 };

typedef enum {
    SF_OPT_END = 0, /* the table's last, zeroed entry */
    SF_OPT_FLAG,    /* int *: set to 1 (no value) */
    SF_OPT_STR,     /* const char **: the value */
    SF_OPT_INT,     /* int *: an integer in [lo, hi] (decimal or 0x hex) */
    SF_OPT_LONG,    /* long *: an integer in [lo, hi] */
    SF_OPT_DOUBLE,  /* double *: a finite number in [lo, hi] */
    SF_OPT_LIST,    /* sf_opt_list *: a repeatable option, every value kept in order */
    SF_OPT_CALL,    /* call(dst, value, err): the program's own parse of the value */
    SF_OPT_CALL0,   /* call(dst, NULL, err): a flag with an action */
} sf_opt_kind;

/* Values of a repeatable option (SF_OPT_LIST), pointers into argv. */
#define SF_OPT_LIST_MAX 64
typedef struct sf_opt_list {
    const char *v[SF_OPT_LIST_MAX];
    int n;
} sf_opt_list;

typedef struct sf_opt {
    const char *name;  /* long name without "--" */
    char key;          /* short letter (-k), 0 = none */
    sf_opt_kind kind;
    void *dst;
    const char *arg;   /* the value's placeholder in --help ("N", "FILE"); NULL for flags */
    const char *help;  /* what it does, one line (more lines: "\n" then the text) */
    double lo, hi;     /* range of SF_OPT_INT, SF_OPT_LONG, SF_OPT_DOUBLE */
    int (*call)(void *dst, const char *value, sf_err *err); /* SF_OPT_CALL*: 0 or -1 + err */
} sf_opt;

typedef struct sf_cmd {
    const char *name;     /* "sim", "stream gen": messages say "semiframe NAME: ..." */
    const char *synopsis; /* after "usage: semiframe NAME ", e.g. "SCENE.ini | --default [options]" */
    const char *about;    /* what the command does (lines end with \n) */
    const sf_opt *opts;   /* the table, ended by {0} */
    int min_args;         /* positional arguments: at least */
    int max_args;         /* at most, -1 = any number */
    const char *more;     /* text after the options (files written, examples); may be NULL */
    const char *program;  /* a bench's own binary name instead of "semiframe NAME" (NULL) */
} sf_cmd;

/* Parse argv[1..argc-1]. Positional arguments are collected in order into args (room
 * for argc entries; pointers into argv), their count into *nargs. Returns -1 after
 * printing the usage or the version (the program exits SF_EXIT_OK), SF_EXIT_USAGE after
 * printing the one-line problem, or 0 when the program should go on. */
int sf_opt_parse(const sf_cmd *cmd, int argc, char **argv, const char **args, int *nargs);
/* The exit code for a non-zero return of sf_opt_parse:
 *   if ((rc = sf_opt_parse(...)) != 0) return sf_opt_exit(rc); */
static inline int sf_opt_exit(int rc) { return rc < 0 ? SF_EXIT_OK : rc; }

/* The usage text (as --help prints it). */
void sf_opt_usage(const sf_cmd *cmd, FILE *fp);

/* Report a usage problem found after parsing (two options that exclude each other, a
 * value out of the scene's range): "semiframe NAME: <message>" on stderr; returns
 * SF_EXIT_USAGE. */
#if defined(__GNUC__)
__attribute__((format(printf, 2, 3)))
#endif
int sf_opt_usage_error(const sf_cmd *cmd, const char *fmt, ...);

/* Report a runtime or input error: "semiframe NAME: <err->msg>" on stderr; returns
 * SF_EXIT_FAIL. */
int sf_opt_fail(const sf_cmd *cmd, const sf_err *err);

/* A warning: "semiframe NAME: warning: <message>" on stderr (the run goes on). */
void sf_opt_warn(const sf_cmd *cmd, const char *msg);

/* The name the programs' messages start with: "semiframe". */
extern const char sf_opt_program[];

#endif
