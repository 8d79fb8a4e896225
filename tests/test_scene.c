/* test_scene.c — the scene parser: the built-in default equals scenes/default.ini,
 * every key takes its documented values, and every bad input is an error that
 * names the file, the line and the problem.
 *
 * Each bad case is a one-line mutation of a scene that parses: the good scene is
 * checked to parse (so the error is due to the mutated line, and the check that
 * expects an error can tell a good scene from a bad one).
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "sf_check.h"
#include "sf_scene.h"

/* A minimal good scene; line numbers below refer to it. */
static const char *base_lines[] = {
    "[scene]",                    /* 1 */
    "name = t1",                  /* 2 */
    "[volume]",                   /* 3 */
    "synthetic = shells",         /* 4 */
    "size = 16 16 16",            /* 5 */
    "[transfer]",                 /* 6 */
    "color = 0 1 1 1",            /* 7 */
    "alpha = 0 0",                /* 8 */
    "alpha = 1 0.5",              /* 9 */
    "[image]",                    /* 10 */
    "width = 32",                 /* 11 */
    "height = 24",                /* 12 */
    "[blocks]",                   /* 13 */
    "grid = 2 1 1",               /* 14 */
    "[chip]",                     /* 15 */
    "W = 12",                     /* 16 */
    "round = 0",                  /* 17 */
    NULL,
};

/* The base text with line `line` (1-based) replaced by `repl` (NULL: unchanged). */
static char *mutate(int line, const char *repl)
{
    static char buf[4096];
    buf[0] = 0;
    for (int i = 0; base_lines[i]; i++) {
        strcat(buf, (i + 1 == line && repl) ? repl : base_lines[i]);
        strcat(buf, "\n");
    }
    return buf;
}

static void bad_case(const char *what, int line, const char *repl, const char *expect)
{
    sf_scene s;
    sf_err err = {{0}};
    int rc = sf_scene_parse_string("t.ini", mutate(line, repl), ".", &s, &err);
    char want_line[32];
    snprintf(want_line, sizeof want_line, "t.ini:%d:", line);
    int ok = rc == -1 && strstr(err.msg, expect) && strstr(err.msg, want_line);
    check(ok, what, "line %d '%s' -> rc=%d \"%s\" (want \"%s\" and \"%s\")", line, repl, rc, err.msg, want_line,
          expect);
}

/* Two scenes formatted as text (fa, fb), to compare. */
static char fa[16384], fb[16384];

/* The base scene parses, with the values it says; the built-in default and
 * scenes/default.ini are the same scene; the formatted text parses back to it. */
static void test_base_and_default(void)
{
    sf_scene s, t;
    sf_err err = {{0}};
    /* The base scene parses, with the values it says. */
    int rc = sf_scene_parse_string("t.ini", mutate(0, NULL), ".", &s, &err);
    check(rc == 0 && s.w == 12 && s.round == 0 && s.grid[0] == 2 && s.width == 32 && s.height == 24 &&
              s.synth == SF_SCENE_SYNTH_SHELLS && s.nalpha == 2 && s.ncolor == 1 && !strcmp(s.name, "t1"),
          "base-scene", "rc=%d %s W=%d round=%d grid=%d %dx%d", rc, err.msg, s.w, s.round, s.grid[0], s.width,
          s.height);

    /* The built-in default and scenes/default.ini are the same scene. */
    rc = sf_scene_default(&s, &err);
    check(rc == 0, "default-parses", "%s", rc ? err.msg : "ok");
    int rc2 = sf_scene_load("scenes/default.ini", &t, &err);
    check(rc2 == 0, "default-file-parses", "%s", rc2 ? err.msg : "ok");
    if (rc == 0 && rc2 == 0) {
        sf_scene_format(&s, fa, sizeof fa, NULL);
        sf_scene_format(&t, fb, sizeof fb, NULL);
        check(!strcmp(fa, fb), "default-file-equals-builtin", "%s", strcmp(fa, fb) ? "differ" : "identical");
        /* ... and the comparison can tell two scenes apart */
        t.w = s.w == 16 ? 12 : 16;
        sf_scene_format(&t, fb, sizeof fb, NULL);
        check(strcmp(fa, fb) != 0, "format-detects-difference", "W changed -> %s", strcmp(fa, fb) ? "differ" : "same");
    }

    /* The formatted text parses back to the same scene. */
    if (rc == 0) {
        sf_scene_format(&s, fa, sizeof fa, NULL);
        rc = sf_scene_parse_string("fmt", fa, ".", &t, &err);
        sf_scene_format(&t, fb, sizeof fb, NULL);
        check(rc == 0 && !strcmp(fa, fb), "format-roundtrip", "%s", rc ? err.msg : (strcmp(fa, fb) ? "differ" : "ok"));
    }
}

/* Bad values: each names file:line and the problem. */
static void test_bad_values(void)
{
    bad_case("unknown-key", 12, "heigth = 24", "unknown key 'heigth'");
    bad_case("unknown-section", 13, "[blokcs]", "unknown section [blokcs]");
    bad_case("w-too-big", 16, "W = 25", "lane width W must be in 8..24");
    bad_case("w-too-small", 16, "W = 7", "lane width W must be in 8..24");
    bad_case("w-not-int", 16, "W = 12.5", "not an integer");
    bad_case("grid-zero", 14, "grid = 0 1 1", "block grid count must be in 1..64");
    bad_case("grid-short", 14, "grid = 2 1", "expected three integers");
    bad_case("round-2", 17, "round = 2", "round");
    bad_case("width-zero", 11, "width = 0", "image width");
    bad_case("duplicate-key", 12, "width = 32", "width given twice");
    bad_case("bad-synthetic", 4, "synthetic = teapot", "not one of");
    bad_case("alpha-range", 9, "alpha = 1 1.5", "opacity must be in [0, 1]");
    bad_case("alpha-order", 9, "alpha = 0 0.5", "values must increase");
    bad_case("color-arity", 7, "color = 0 1 1", "expected 'value r g b'");
    bad_case("syntax", 10, "image width", "syntax error");
    bad_case("trailing-junk", 11, "width = 32 px", "not an integer");
    bad_case("key-outside-section", 1, "width = 3", "outside any section");
}

/* Whole-file problems. */
static void test_whole_file(void)
{
    sf_scene s;
    sf_err err = {{0}};
    int rc;
    const char *no_vol = "[transfer]\ncolor = 0 1 1 1\nalpha = 0 0\n";
    rc = sf_scene_parse_string("nv.ini", no_vol, ".", &s, &err);
    check(rc == -1 && strstr(err.msg, "nv.ini") && strstr(err.msg, "no volume"), "no-volume", "%s", err.msg);
    const char *both = "[volume]\nfile = x.nrrd\nsynthetic = ramp\nsize = 4 4 4\n[transfer]\ncolor = 0 1 1 "
                       "1\nalpha = 0 0\n";
    rc = sf_scene_parse_string("both.ini", both, ".", &s, &err);
    check(rc == -1 && strstr(err.msg, "both file and synthetic"), "file-and-synthetic", "%s", err.msg);
    rc = sf_scene_load("build/no/such/scene.ini", &s, &err);
    check(rc == -1 && strstr(err.msg, "build/no/such/scene.ini") && strstr(err.msg, "cannot open"),
          "missing-scene-file", "%s", err.msg);
    const char *more = "[volume]\nsynthetic = ramp\nsize = 4 4 4\n[blocks]\ngrid = 8 1 1\n[transfer]\ncolor = 0 1 "
                       "1 1\nalpha = 0 0\n";
    rc = sf_scene_parse_string("more.ini", more, ".", &s, &err);
    check(rc == -1 && strstr(err.msg, "more blocks than voxels"), "grid-exceeds-volume", "%s", err.msg);
}

/* Text forms: CRLF line ends and a UTF-8 byte-order mark parse like the plain
 * text; an overlong line is an error of its own (not a silent split). */
static void test_text_forms(void)
{
    sf_scene s, t;
    sf_err err = {{0}};
    char want[96];
    int rc;
    char crlf[4096] = "\xef\xbb\xbf", *p = crlf + 3;
    for (const char *q = mutate(0, NULL); *q; q++) {
        if (*q == '\n')
            *p++ = '\r';
        *p++ = *q;
    }
    *p = 0;
    rc = sf_scene_parse_string("crlf.ini", crlf, ".", &t, &err);
    sf_scene_parse_string("t.ini", mutate(0, NULL), ".", &s, &err);
    sf_scene_format(&s, fa, sizeof fa, NULL);
    if (rc == 0)
        sf_scene_format(&t, fb, sizeof fb, NULL);
    check(rc == 0 && !strcmp(fa, fb), "crlf-bom", "%s", rc ? err.msg : (strcmp(fa, fb) ? "differs" : "same scene"));
    char longl[600];
    memset(longl, 'x', 300);
    strcpy(longl + 300, " = 1");
    bad_case("overlong-line", 12, longl, "line longer than");

    /* The limit is the library's (inih reads fa longer line as two: the tail of fa
     * long comment would become fa key); the message gives it, and the boundary
     * is exact: fa line of max characters is read, one more is refused. */
    int max = sf_scene_max_line();
    snprintf(want, sizeof want, "line longer than %d characters", max);
    memset(longl, 'x', sizeof longl);
    longl[0] = ';';
    strcpy(longl + max + 1, "width = 9"); /* past inih's buffer: read alone, a key */
    bad_case("overlong-comment-with-key", 11, longl, want);
    longl[max] = 0;
    memset(longl + 1, 'x', (size_t)max - 1);
    rc = sf_scene_parse_string("t.ini", mutate(2, longl), ".", &t, &err);
    check(rc == 0 && (int)strlen(longl) == max, "line-at-limit", "a %zu-character comment line: %s", strlen(longl),
          rc ? err.msg : "read");
    strcat(longl, "x");
    rc = sf_scene_parse_string("t.ini", mutate(2, longl), ".", &t, &err);
    check(rc == -1 && strstr(err.msg, "t.ini:2: ") && strstr(err.msg, want), "line-over-limit",
          "a %zu-character comment line: %s", strlen(longl), err.msg);
}

/* A directory is no scene file (fopen takes one; it would read as empty). */
static void test_directory(void)
{
    sf_scene s;
    sf_err err = {{0}};
    int rc = sf_scene_load("scenes", &s, &err);
    check(rc == -1 && !strcmp(err.msg, "scenes: scene is not a regular file"), "scene-is-directory", "%s", err.msg);
}

/* The writer writes only what the reader reads: a volume path that outgrows a
 * line once resolved against the scene's directory is refused, naming the scene;
 * a path whose line is exactly at the limit is written and reads back the same. */
static void test_writer_line_limit(void)
{
    sf_scene s, t;
    sf_err err = {{0}};
    char want[96];
    int rc;
    int max = sf_scene_max_line();
    char dir[512], txt[512];
    const char *tail = "[transfer]\ncolor = 0 1 1 1\nalpha = 0 0\n";
    /* "file = " + dir + "/v.nrrd" = max + 1 characters, dir absolute (paths are
     * resolved to absolute ones), under the current directory */
    size_t dl = (size_t)max + 1 - strlen("file = ") - strlen("/v.nrrd");
    if (!getcwd(dir, sizeof dir))
        dir[0] = 0;
    size_t cl = strlen(dir);
    dir[cl] = '/';
    memset(dir + cl + 1, 'd', dl - cl - 1);
    dir[dl] = 0;
    snprintf(txt, sizeof txt, "[volume]\nfile = v.nrrd\n%s", tail);
    rc = sf_scene_parse_string("lp.ini", txt, dir, &s, &err);
    int rf = rc == 0 ? sf_scene_format(&s, fa, sizeof fa, &err) : 0;
    snprintf(want, sizeof want, "would be %d characters, longer than the %d", max + 1, max);
    check(rc == 0 && rf == -1 && !strncmp(err.msg, "lp.ini: ", 8) && strstr(err.msg, want), "format-refuses-long-line",
          "parse %d, format %d: %s", rc, rf, err.msg);
    dir[dl - 1] = 0;
    rc = sf_scene_parse_string("lp.ini", txt, dir, &s, &err);
    rf = rc == 0 ? sf_scene_format(&s, fa, sizeof fa, &err) : -1;
    int rt = rf == 0 ? sf_scene_parse_string("lp-roundtrip.ini", fa, ".", &t, &err) : -1;
    if (rt == 0)
        sf_scene_format(&t, fb, sizeof fb, NULL);
    check(rf == 0 && rt == 0 && !strcmp(fa, fb), "format-line-at-limit", "file line of %zu characters: %s",
          strlen("file = ") + strlen(s.file), rt ? err.msg : (strcmp(fa, fb) ? "round trip differs" : "round trip"));
}

/* Paths: relative to the scene's directory, $SHARED_DATA from the environment. */
static void test_paths(void)
{
    sf_scene s;
    sf_err err = {{0}};
    int rc;
    const char *f = "[volume]\nfile = vol/x.nrrd\n[transfer]\ncolor = 0 1 1 1\nalpha = 0 0\n";
    rc = sf_scene_parse_string("p.ini", f, "scenes", &s, &err);
    char want_path[4200], real[4096];
    snprintf(want_path, sizeof want_path, "%s/vol/x.nrrd", realpath("scenes", real) ? real : "?");
    check(rc == 0 && !strcmp(s.file, want_path), "relative-path", "%s (absolute, from the scene's folder)",
          rc ? err.msg : s.file);
    setenv("SHARED_DATA", "/data/here", 1);
    const char *g = "[volume]\nfile = $SHARED_DATA/headsq.nhdr\n[transfer]\ncolor = 0 1 1 1\nalpha = 0 0\n";
    rc = sf_scene_parse_string("p.ini", g, "scenes", &s, &err);
    check(rc == 0 && !strcmp(s.file, "/data/here/headsq.nhdr"), "shared-data-path", "%s",
          rc ? err.msg : s.file);
}

/* Overrides use the same checks. */
static void test_overrides(void)
{
    sf_scene s;
    sf_err err = {{0}};
    int rc;
    sf_scene_parse_string("t.ini", mutate(0, NULL), ".", &s, &err);
    rc = sf_scene_override(&s, "image.width=64", &err);
    check(rc == 0 && s.width == 64, "override", "rc=%d width=%d", rc, s.width);
    rc = sf_scene_override(&s, "chip.W=30", &err);
    check(rc == -1 && strstr(err.msg, "--set chip.W=30") && strstr(err.msg, "8..24") && s.w == 12,
          "override-bad", "%s (W stays %d)", err.msg, s.w);
    rc = sf_scene_override(&s, "chip.Q=1", &err);
    check(rc == -1 && strstr(err.msg, "unknown key 'Q'"), "override-unknown", "%s", err.msg);
}

int main(void)
{
    test_base_and_default();
    test_bad_values();
    test_whole_file();
    test_text_forms();
    test_directory();
    test_writer_line_limit();
    test_paths();
    test_overrides();
    return check_exit();
}
