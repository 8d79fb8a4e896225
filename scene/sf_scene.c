/* sf_scene.c — reading scene files (INI, through inih) and the built-in default
 * scene (see sf_scene.h; keys documented in docs/sim.md).
 *
 * inih does the lexing; this file knows the keys. inih's handler gets no line
 * number in the Debian build (INI_HANDLER_LINENO 0), so the text is fed through
 * our own line reader, which counts lines and also catches section headers that
 * have no keys (inih would never tell us about an empty unknown section).
 *
 * Long lines: inih reads into a fixed buffer (INI_MAX_LINE = 200 bytes in Debian's
 * libinih 55) and silently parses the rest of a longer line as a line of its own
 * (a long comment ending in "width = 9" would set the width). The reader refuses a
 * line that does not fit ("FILE:LINE: line longer than 198 characters") and ends the
 * stream at the first error; sf_scene_format refuses to write such a line.
 */
#include "sf_scene.h"

#include <sys/stat.h>

#include <ctype.h>
#include <errno.h>
#include <ini.h>
#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "sf_arith.h"
#include "sf_file.h"
#include "sf_kd.h"
#include "sf_paths.h"
#include "sf_render.h"

/* The default scene. scenes/default.ini holds the same text (tests/test_scene.c
 * checks that they parse to the same scene). */
const char sf_scene_default_text[] =
    "; default.ini — the scene built into semiframe (`make sim` with no SCENE=).\n"
    "; The Marschner-Lobb test signal (a synthetic volume, so no data file is needed),\n"
    "; its f = 0.5 level as a thin shaded shell, 2x2x2 blocks, W=16.\n"
    "[scene]\n"
    "name = default\n"
    "\n"
    "[volume]\n"
    "synthetic = marschner-lobb\n"
    "size = 128 128 128\n"
    "\n"
    "[transfer]\n"
    "; value  r g b\n"
    "color = 0.00  0.20 0.40 1.00\n"
    "color = 0.46  0.30 0.55 1.00\n"
    "color = 0.50  1.00 0.85 0.45\n"
    "color = 0.54  1.00 0.40 0.15\n"
    "color = 1.00  1.00 0.20 0.10\n"
    "; value  opacity (per voxel step)\n"
    "alpha = 0.00  0.00\n"
    "alpha = 0.44  0.00\n"
    "alpha = 0.50  0.70\n"
    "alpha = 0.56  0.00\n"
    "alpha = 1.00  0.00\n"
    "gradient_opacity = off\n"
    "classify = post\n"
    "\n"
    "[camera]\n"
    "projection = parallel\n"
    "azimuth = 35\n"
    "elevation = 45\n"
    "zoom = 1.25\n"
    "up = 0 0 1\n"
    "\n"
    "[image]\n"
    "width = 256\n"
    "height = 256\n"
    "background = 0.05 0.05 0.08\n"
    "\n"
    "[render]\n"
    "mode = volume\n"
    "step = 0.5\n"
    "early_termination = 0.002\n"
    "interpolation = trilinear\n"
    "shading = on\n"
    "light = 0.4 0.6 1.0\n"
    "ambient = 0.3\n"
    "diffuse = 0.6\n"
    "specular = 0.3\n"
    "shininess = 24\n"
    "threads = 2\n"
    "\n"
    "[blocks]\n"
    "grid = 2 2 2\n"
    "\n"
    "[chip]\n"
    "W = 16\n"
    "round = 1\n";

/* Built-in values for keys a file leaves out (the volume and transfer function
 * have none: a file must give them; an isosurface scene must give its isovalue). The
 * renderer's keys default to the renderer's own defaults (sf_render_opts_default), the
 * chip's to the chip's (sf_arith.h): one source each, and docs/sim.md's key table is
 * generated from this (sf_scene_keys_markdown). */
static void scene_builtin(sf_scene *s)
{
    sf_render_opts o;
    sf_render_opts_default(&o);
    memset(s, 0, sizeof *s);
    snprintf(s->name, sizeof s->name, "scene");
    s->proj = SF_SCENE_PARALLEL;
    s->distance = 2.0;
    s->fov = 30.0;
    s->zoom = 1.0;
    s->up[2] = 1.0;
    s->width = o.width;
    s->height = o.height;
    s->mode = o.mode;
    s->isovalue = NAN; /* required in isosurface mode */
    s->step = 1.0;     /* the renderer's step 0: one voxel of the smallest spacing */
    s->early_termination = o.et_threshold;
    s->trilinear = o.interp == SF_INTERP_TRILINEAR;
    s->precision = (int)o.precision;
    s->classify_pre = o.classify == SF_CLASSIFY_PRE;
    s->gradient_opacity = o.gradient_opacity;
    s->shading = o.shading;
    memcpy(s->light, o.light, sizeof s->light);
    s->ambient = o.ka, s->diffuse = o.kd, s->specular = o.ks, s->shininess = o.shininess;
    s->threads = o.threads;
    memcpy(s->grid, o.grid, sizeof s->grid);
    s->w = SF_W_DEFAULT;
    s->round = SF_ROUND_DEFAULT;
}

/* ------------------------------------------------------------------------ */
/* Value parsers: the whole value must parse, and range is checked by the key. */

static const char *skip_ws(const char *p)
{
    while (*p && isspace((unsigned char)*p))
        p++;
    return p;
}

/* n numbers separated by spaces and/or commas: each is read by one(p, &end, i), which
 * stores it and returns 0, or -1 when [p, ...) is no such number. */
static int parse_list(const char *v, int n, int (*one)(const char *p, char **end, void *out, int i), void *out)
{
    const char *p = v;
    for (int i = 0; i < n; i++) {
        p = skip_ws(p);
        if (i > 0 && *p == ',')
            p = skip_ws(p + 1);
        char *end;
        errno = 0;
        if (one(p, &end, out, i))
            return -1;
        p = end;
    }
    return *skip_ws(p) ? -1 : 0;
}

static int one_double(const char *p, char **end, void *out, int i)
{
    double d = strtod(p, end);
    if (*end == p || errno == ERANGE || !isfinite(d))
        return -1;
    ((double *)out)[i] = d;
    return 0;
}

static int one_int(const char *p, char **end, void *out, int i)
{
    long l = strtol(p, end, 10);
    if (*end == p || errno == ERANGE || l < -1000000000L || l > 1000000000L)
        return -1;
    /* "2.5" must not read as 2 */
    if (**end == '.' || **end == 'e' || **end == 'E')
        return -1;
    ((int *)out)[i] = (int)l;
    return 0;
}

/* Parse n doubles / n ints separated by spaces and/or commas. */
static int parse_doubles(const char *v, double *out, int n) { return parse_list(v, n, one_double, out); }
static int parse_ints(const char *v, int *out, int n) { return parse_list(v, n, one_int, out); }

static int parse_bool(const char *v, int *out)
{
    static const char *yes[] = {"on", "yes", "true", "1"}, *no[] = {"off", "no", "false", "0"};
    for (int i = 0; i < 4; i++) {
        if (!strcmp(v, yes[i]))
            return *out = 1, 0;
        if (!strcmp(v, no[i]))
            return *out = 0, 0;
    }
    return -1;
}

/* ------------------------------------------------------------------------ */
/* The key table. */

typedef enum { K_INT, K_DOUBLE, K_INT3, K_DOUBLE3, K_BOOL, K_ENUM, K_NAME, K_SPECIAL } key_kind;

typedef struct key_def {
    const char *section, *name;
    key_kind kind;
    size_t off;
    double min, max;         /* range for numbers (each component for vectors) */
    const char *const *enums; /* K_ENUM: names, NULL-terminated; value = index */
    const char *what;        /* shown in range errors */
    const char *doc;         /* docs/sim.md's key table (sf_scene_keys_markdown) */
} key_def;

static const char *const synth_names[] = {"none", "marschner-lobb", "shepp-logan", "shells", "ramp", NULL};
static const char *const proj_names[] = {"parallel", "perspective", NULL};
static const char *const mode_names[] = {"volume", "isosurface", NULL};
static const char *const interp_names[] = {"nearest", "trilinear", NULL};
static const char *const classify_names[] = {"post", "pre", NULL};
static const char *const precision_names[] = {"double", "single", NULL};
static const char *const raw_type_names[] = {"uint8", "uint16", "int16", "float32", NULL};
static const char *const endian_names[] = {"little", "big", NULL};

#define OFF(f) offsetof(sf_scene, f)
static const key_def keys[] = {
    {"scene", "name", K_NAME, OFF(name), 0, 0, NULL, "scene name",
     "output folder name: letters, digits, `-_.` (default: the file's base name)"},
    {"volume", "file", K_SPECIAL, 0, 0, 0, NULL, "volume file",
     "a volume file (.nrrd .nhdr .mhd .mha .vtk .nii .nii.gz .dcm, a DICOM series directory, or raw with `raw_dims`/`raw_type`; docs/volumes.md), relative to the scene file's folder (the shipped scenes read `../data/`); `$SHARED_DATA/x` reads from the `SHARED_DATA` environment variable (docs/install.md)"},
    {"volume", "synthetic", K_SPECIAL, 0, 0, 0, NULL, "synthetic volume",
     "`marschner-lobb`, `shepp-logan`, `shells`, `ramp` (volume/sf_synth.h), with `size`"},
    {"volume", "size", K_INT3, OFF(size), 2, SF_SCENE_MAX_DIM, NULL, "synthetic volume size",
     "synthetic volume voxels X Y Z"},
    {"volume", "raw_dims", K_SPECIAL, 0, 1, SF_SCENE_MAX_DIM, NULL, "raw dims",
     "raw files: voxels X Y Z"},
    {"volume", "raw_type", K_ENUM, OFF(raw_type), 0, 0, raw_type_names, "raw voxel type",
     "raw files: `uint8`, `uint16`, `int16`, `float32`"},
    {"volume", "raw_endian", K_ENUM, OFF(raw_big_endian), 0, 0, endian_names, "raw byte order",
     "raw files: `little` or `big`"},
    {"volume", "spacing", K_DOUBLE3, OFF(spacing), 1e-6, 1e6, NULL, "voxel spacing",
     "override the file's voxel spacing X Y Z"},
    {"transfer", "color", K_SPECIAL, 0, 0, 0, NULL, "colour control point",
     "`value r g b`: a colour control point (repeat; values increasing; r g b in [0,1])"},
    {"transfer", "alpha", K_SPECIAL, 0, 0, 0, NULL, "opacity control point",
     "`value opacity`: an opacity control point, opacity per voxel step (repeat)"},
    {"transfer", "gradient_opacity", K_BOOL, OFF(gradient_opacity), 0, 0, NULL, NULL,
     "`on`/`off`: Levoy's gradient-magnitude opacity modulation"},
    {"transfer", "classify", K_ENUM, OFF(classify_pre), 0, 0, classify_names, "classification order",
     "`post` (interpolate, then classify) or `pre`"},
    {"camera", "projection", K_ENUM, OFF(proj), 0, 0, proj_names, "projection",
     "`parallel` or `perspective`"},
    {"camera", "azimuth", K_DOUBLE, OFF(azimuth), -3600, 3600, NULL, "azimuth (degrees)",
     "degrees: the eye orbits the volume centre; 0 is on the -y side, positive turns counter-clockwise seen from +z"},
    {"camera", "elevation", K_DOUBLE, OFF(elevation), -90, 90, NULL, "elevation (degrees)",
     "degrees above the xy plane"},
    {"camera", "distance", K_DOUBLE, OFF(distance), 0.01, 1000, NULL, "eye distance (volume diagonals)",
     "perspective: eye distance from the centre in volume diagonals"},
    {"camera", "fov", K_DOUBLE, OFF(fov), 1, 170, NULL, "field of view (degrees)",
     "perspective: vertical field of view, degrees"},
    {"camera", "zoom", K_DOUBLE, OFF(zoom), 0.01, 100, NULL, "zoom",
     "> 1 magnifies (1: the bounding sphere fills the image)"},
    {"camera", "up", K_DOUBLE3, OFF(up), -1e6, 1e6, NULL, "up vector",
     "up vector, world coordinates"},
    {"image", "width", K_INT, OFF(width), 1, SF_SCENE_MAX_IMAGE, NULL, "image width",
     "pixels"},
    {"image", "height", K_INT, OFF(height), 1, SF_SCENE_MAX_IMAGE, NULL, "image height",
     "pixels"},
    {"image", "background", K_DOUBLE3, OFF(background), 0, 1, NULL, "background colour",
     "display background r g b in [0,1]"},
    {"render", "mode", K_ENUM, OFF(mode), 0, 0, mode_names, "mode",
     "`volume` (the chip's volume mode) or `isosurface` (its Z mode, needs `isovalue`)"},
    {"render", "isovalue", K_DOUBLE, OFF(isovalue), -1e30, 1e30, NULL, "isovalue",
     "isosurface mode: the surface's value, in the volume's units (required there)"},
    {"render", "step", K_DOUBLE, OFF(step), 0.001, 16, NULL, "step (voxels)",
     "sample spacing along a ray, in voxels of the smallest spacing"},
    {"render", "early_termination", K_DOUBLE, OFF(early_termination), 0, 1, NULL,
     "early-termination threshold",
     "stop a ray when T falls below this; 0 = never"},
    {"render", "interpolation", K_ENUM, OFF(trilinear), 0, 0, interp_names, "interpolation",
     "`trilinear` or `nearest`"},
    {"render", "precision", K_ENUM, OFF(precision), 0, 0, precision_names, "precision",
     "`double` (the ground truth's arithmetic) or `single` (float lanes, eight rays a vector; within the bound of docs/error-model.md; trilinear post-classified volume mode without gradient opacity, other settings render in double)"},
    {"render", "shading", K_BOOL, OFF(shading), 0, 0, NULL, NULL,
     "`on`/`off`: Blinn-Phong shading"},
    {"render", "light", K_DOUBLE3, OFF(light), -1e6, 1e6, NULL, "light direction",
     "light direction, camera-relative (x right, y up, z towards the viewer); `0 0 0` = headlight"},
    {"render", "ambient", K_DOUBLE, OFF(ambient), 0, 1, NULL, "ambient coefficient",
     "Blinn-Phong ambient coefficient"},
    {"render", "diffuse", K_DOUBLE, OFF(diffuse), 0, 1, NULL, "diffuse coefficient",
     "Blinn-Phong diffuse coefficient"},
    {"render", "specular", K_DOUBLE, OFF(specular), 0, 1, NULL, "specular coefficient",
     "Blinn-Phong specular coefficient"},
    {"render", "shininess", K_DOUBLE, OFF(shininess), 1, 1000, NULL, "shininess",
     "Blinn-Phong exponent"},
    {"render", "threads", K_INT, OFF(threads), 0, SF_SCENE_MAX_THREADS, NULL, "thread count (0: one per CPU)",
     "render threads, 0 = one per CPU; the output does not depend on it"},
    {"blocks", "grid", K_INT3, OFF(grid), 1, 64, NULL, "block grid count",
     "blocks along x y z (at most 4096 in all)"},
    {"chip", "W", K_INT, OFF(w), SF_W_MIN, SF_W_MAX, NULL, "lane width W",
     "lane width"},
    {"chip", "round", K_INT, OFF(round), 0, 1, NULL, "round (0 truncating, 1 rounded)",
     "1 = correctly rounded `sf_mul`, 0 = truncating"},
};
#undef OFF
#define NKEYS (int)(sizeof keys / sizeof keys[0])

static int key_index(const char *section, const char *name)
{
    for (int i = 0; i < NKEYS; i++)
        if (!strcmp(keys[i].section, section) && !strcmp(keys[i].name, name))
            return i;
    return 0; /* not reached for the names used in this file */
}

static const char *const sections[] = {"scene", "volume", "transfer", "camera", "image", "render", "blocks", "chip"};

const char *sf_scene_synth_name(sf_scene_synth k)
{
    return (k >= 0 && k <= SF_SCENE_SYNTH_RAMP) ? synth_names[k] : "?";
}

/* ------------------------------------------------------------------------ */
/* Parse state. */

typedef struct parse_ctx {
    const char *name;      /* for messages */
    const char *base_dir;  /* relative volume paths start here */
    sf_scene *s;
    sf_err *err;
    int line;              /* line the reader last started */
    int at_line_start;
    int failed;            /* first error recorded */
    unsigned char seen[NKEYS];
    int saw_file, saw_synth, saw_color, saw_alpha, saw_raw_dims;
    /* input: exactly one of fp / text */
    FILE *fp;
    const char *text;
} parse_ctx;

#if defined(__GNUC__)
__attribute__((format(printf, 2, 3)))
#endif
static int fail(parse_ctx *c, const char *fmt, ...)
{
    if (c->failed)
        return 0;
    c->failed = 1;
    char msg[400];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    if (c->line > 0)
        sf_err_set(c->err, "%s:%d: %s", c->name, c->line, msg);
    else
        sf_err_set(c->err, "%s: %s", c->name, msg);
    return 0; /* inih: handler error */
}

static int known_section(const char *sec)
{
    for (size_t i = 0; i < sizeof sections / sizeof sections[0]; i++)
        if (!strcmp(sec, sections[i]))
            return 1;
    return 0;
}

/* Check a line before inih sees it: section names, and lines that are no key. */
static void check_header(parse_ctx *c, const char *line)
{
    const char *p = skip_ws(line);
    if (!*p || *p == ';' || *p == '#')
        return;
    if (*p != '[') {
        /* inih only reports a malformed line at the end of the file; say it here,
         * before a later line's error hides it */
        if (!strchr(p, '=') && !strchr(p, ':'))
            fail(c, "syntax error (expected 'key = value' or '[section]')");
        return;
    }
    const char *e = strchr(p, ']');
    if (!e)
        return; /* inih reports the syntax error */
    char sec[64];
    size_t n = (size_t)(e - p - 1);
    if (n >= sizeof sec) {
        fail(c, "unknown section [%.40s...]", p + 1);
        return;
    }
    memcpy(sec, p + 1, n);
    sec[n] = 0;
    if (!known_section(sec))
        fail(c, "unknown section [%s] (sections: scene volume transfer camera image render blocks chip)", sec);
}

/* The longest line inih reads whole, without its line end: its buffer of num bytes
 * less the newline and the terminating 0. */
static int line_max(int num) { return num - 2; }

/* The buffer size is fixed when the library is built, so it is asked of the library:
 * the size it offers a reader. */
static char *probe_reader(char *str, int num, void *stream)
{
    (void)str;
    *(int *)stream = num;
    return NULL;
}

static int probe_handler(void *user, const char *section, const char *name, const char *value)
{
    (void)user, (void)section, (void)name, (void)value;
    return 1;
}

int sf_scene_max_line(void)
{
    int num = 0;
    ini_parse_stream(probe_reader, &num, probe_handler, NULL);
    return line_max(num > 2 ? num : INI_MAX_LINE); /* (no reader call: out of memory) */
}

/* inih line reader: counts lines, checks headers, refuses overlong lines; after the
 * first error it ends the stream, so that inih parses nothing more. */
static char *reader(char *str, int num, void *stream)
{
    parse_ctx *c = stream;
    char *r;
    if (c->failed)
        return NULL;
    if (c->fp) {
        r = fgets(str, num, c->fp);
        if (!r && ferror(c->fp))
            fail(c, "cannot read: %s", strerror(errno));
    } else {
        if (!*c->text)
            return NULL;
        int i = 0;
        while (i < num - 1 && c->text[0]) {
            char ch = *c->text++;
            str[i++] = ch;
            if (ch == '\n')
                break;
        }
        str[i] = 0;
        r = str;
    }
    if (!r)
        return NULL;
    size_t len = strlen(str);
    int complete = len > 0 && str[len - 1] == '\n';
    if (c->at_line_start) {
        c->line++;
        if (!complete && (int)len == num - 1)
            fail(c, "line longer than %d characters", line_max(num));
        /* a UTF-8 byte-order mark on the first line (inih skips it too) */
        const char *p = str;
        if (c->line == 1 && !strncmp(p, "\xef\xbb\xbf", 3))
            p += 3;
        check_header(c, p);
    }
    c->at_line_start = complete;
    return c->failed ? NULL : r;
}

/* Where "$SHARED_DATA/" points when the environment does not say: the folder of
 * sample volumes laid beside a source tree (its ../shared/data), else the installed
 * share directory's data/. */
static void shared_data_default(char *buf, size_t len)
{
    char share[4096];
    sf_err e;
    buf[0] = 0;
    if (sf_paths_share(share, sizeof share, &e))
        return;
    if (sf_paths_in_tree(share))
        snprintf(buf, len, "%.4000s/../shared/data", share);
    else
        snprintf(buf, len, "%.4000s/data", share);
}

/* A volume path as the scene gives it, made absolute: relative to the scene file's
 * folder, or to $SHARED_DATA. Absolute paths keep a printed scene (--print-scene)
 * readable from wherever it is saved. */
static int set_path(parse_ctx *c, const char *value)
{
    sf_scene *s = c->s;
    const char *prefix = "$SHARED_DATA/";
    char dir[4096], joined[8300];
    const char *rel = value;
    if (!strncmp(value, prefix, strlen(prefix))) {
        const char *sd = getenv("SHARED_DATA");
        if (sd && *sd)
            snprintf(dir, sizeof dir, "%s", sd);
        else
            shared_data_default(dir, sizeof dir);
        if (!dir[0])
            return fail(c, "file = '%s': SHARED_DATA is not set and there is no default", value);
        rel = value + strlen(prefix);
    } else if (value[0] == '/') {
        dir[0] = 0;
    } else {
        snprintf(dir, sizeof dir, "%s", c->base_dir && *c->base_dir ? c->base_dir : ".");
    }
    if (dir[0]) {
        char real[4096], cwd[4096];
        if (realpath(dir, real))
            snprintf(dir, sizeof dir, "%s", real);
        else if (dir[0] != '/' && getcwd(cwd, sizeof cwd))
            snprintf(real, sizeof real, "%.2000s/%.2000s", cwd, dir), snprintf(dir, sizeof dir, "%s", real);
        snprintf(joined, sizeof joined, "%s/%s", dir, rel);
    } else {
        snprintf(joined, sizeof joined, "%s", rel);
    }
    int n = snprintf(s->file, sizeof s->file, "%s", joined);
    if (n < 0 || (size_t)n >= sizeof s->file)
        return fail(c, "volume file path too long");
    return 1;
}

static int special(parse_ctx *c, const char *section, const char *name, const char *value)
{
    sf_scene *s = c->s;
    (void)section;
    if (!strcmp(name, "file")) {
        if (!*value)
            return fail(c, "file: empty path");
        c->saw_file = 1;
        s->synth = SF_SCENE_SYNTH_NONE;
        return set_path(c, value);
    }
    if (!strcmp(name, "synthetic")) {
        for (int i = 1; synth_names[i]; i++)
            if (!strcmp(value, synth_names[i])) {
                c->saw_synth = 1;
                s->synth = (sf_scene_synth)i;
                s->file[0] = 0;
                return 1;
            }
        return fail(c, "synthetic = '%s': not one of marschner-lobb, shepp-logan, shells, ramp", value);
    }
    if (!strcmp(name, "raw_dims")) {
        if (parse_ints(value, s->raw_dims, 3))
            return fail(c, "raw_dims = '%s': expected three integers", value);
        for (int a = 0; a < 3; a++)
            if (s->raw_dims[a] < 1 || s->raw_dims[a] > 65536)
                return fail(c, "raw_dims = '%s': each must be in 1..65536", value);
        c->saw_raw_dims = 1;
        s->raw = 1;
        return 1;
    }
    if (!strcmp(name, "color")) {
        double d[4];
        if (parse_doubles(value, d, 4))
            return fail(c, "color = '%s': expected 'value r g b'", value);
        if (!c->saw_color)
            s->ncolor = 0; /* a file's points replace the built-in ones */
        c->saw_color = 1;
        if (s->ncolor >= SF_SCENE_MAX_POINTS)
            return fail(c, "more than %d colour points", SF_SCENE_MAX_POINTS);
        for (int i = 1; i < 4; i++)
            if (d[i] < 0 || d[i] > 1)
                return fail(c, "color = '%s': r g b must be in [0, 1]", value);
        if (s->ncolor && d[0] <= s->color[s->ncolor - 1].v)
            return fail(c, "color = '%s': values must increase (previous %g)", value, s->color[s->ncolor - 1].v);
        s->color[s->ncolor++] = (sf_scene_color_pt){d[0], d[1], d[2], d[3]};
        return 1;
    }
    if (!strcmp(name, "alpha")) {
        double d[2];
        if (parse_doubles(value, d, 2))
            return fail(c, "alpha = '%s': expected 'value opacity'", value);
        if (!c->saw_alpha)
            s->nalpha = 0;
        c->saw_alpha = 1;
        if (s->nalpha >= SF_SCENE_MAX_POINTS)
            return fail(c, "more than %d opacity points", SF_SCENE_MAX_POINTS);
        if (d[1] < 0 || d[1] > 1)
            return fail(c, "alpha = '%s': opacity must be in [0, 1]", value);
        if (s->nalpha && d[0] <= s->alpha[s->nalpha - 1].v)
            return fail(c, "alpha = '%s': values must increase (previous %g)", value, s->alpha[s->nalpha - 1].v);
        s->alpha[s->nalpha++] = (sf_scene_alpha_pt){d[0], d[1]};
        return 1;
    }
    return fail(c, "internal: no handler for %s", name);
}

static int range_fail(parse_ctx *c, const key_def *k, const char *value)
{
    if (k->kind == K_INT || k->kind == K_INT3)
        return fail(c, "%s = '%s': %s must be in %d..%d", k->name, value, k->what, (int)k->min, (int)k->max);
    return fail(c, "%s = '%s': %s must be in [%g, %g]", k->name, value, k->what, k->min, k->max);
}

/* A number key: one or three integers or numbers, each within [k->min, k->max]. */
static int set_numbers(parse_ctx *c, const key_def *k, const char *value)
{
    static const char *const not_parsed[2][2] = {{"not a number", "expected three numbers"},
                                                 {"not an integer", "expected three integers"}};
    int is_int = k->kind == K_INT || k->kind == K_INT3;
    int n = k->kind == K_INT3 || k->kind == K_DOUBLE3 ? 3 : 1;
    int iv[3];
    double dv[3];
    if (is_int ? parse_ints(value, iv, n) : parse_doubles(value, dv, n))
        return fail(c, "%s = '%s': %s", k->name, value, not_parsed[is_int][n == 3]);
    for (int a = 0; a < n; a++) {
        double v = is_int ? iv[a] : dv[a];
        if (v < k->min || v > k->max)
            return range_fail(c, k, value);
    }
    char *dst = (char *)c->s + k->off;
    if (is_int)
        memcpy(dst, iv, (size_t)n * sizeof *iv);
    else
        memcpy(dst, dv, (size_t)n * sizeof *dv);
    return 1;
}

static int set_key(parse_ctx *c, const key_def *k, const char *value)
{
    char *base = (char *)c->s;
    switch (k->kind) {
    case K_INT:
    case K_INT3:
    case K_DOUBLE:
    case K_DOUBLE3:
        return set_numbers(c, k, value);
    case K_BOOL: {
        int v;
        if (parse_bool(value, &v))
            return fail(c, "%s = '%s': expected on or off", k->name, value);
        *(int *)(base + k->off) = v;
        return 1;
    }
    case K_ENUM: {
        char list[200] = "";
        for (int i = 0; k->enums[i]; i++) {
            if (!strcmp(value, k->enums[i])) {
                *(int *)(base + k->off) = i;
                return 1;
            }
            size_t l = strlen(list);
            snprintf(list + l, sizeof list - l, "%s%s", i ? ", " : "", k->enums[i]);
        }
        return fail(c, "%s = '%s': not one of %s", k->name, value, list);
    }
    case K_NAME: {
        size_t n = strlen(value);
        if (n == 0 || n >= sizeof c->s->name)
            return fail(c, "%s = '%s': must be 1..%zu characters", k->name, value, sizeof c->s->name - 1);
        for (size_t i = 0; i < n; i++)
            if (!isalnum((unsigned char)value[i]) && value[i] != '-' && value[i] != '_' && value[i] != '.')
                return fail(c, "%s = '%s': only letters, digits, '-', '_' and '.' (it names a directory)", k->name,
                            value);
        if (value[0] == '.')
            return fail(c, "%s = '%s': must not start with '.'", k->name, value);
        memcpy(c->s->name, value, n + 1);
        return 1;
    }
    case K_SPECIAL:
        return special(c, k->section, k->name, value);
    }
    return fail(c, "internal: bad key kind");
}

static int handler(void *user, const char *section, const char *name, const char *value)
{
    parse_ctx *c = user;
    if (c->failed)
        return 1; /* keep only the first error; let inih finish quietly */
    if (!*section)
        return fail(c, "key '%s' outside any section", name);
    if (!known_section(section))
        return 0; /* already reported by check_header */
    for (int i = 0; i < NKEYS; i++) {
        const key_def *k = &keys[i];
        if (strcmp(section, k->section) || strcmp(name, k->name))
            continue;
        int repeatable = k->kind == K_SPECIAL && (!strcmp(k->name, "color") || !strcmp(k->name, "alpha"));
        if (c->seen[i] && !repeatable)
            return fail(c, "[%s] %s given twice", section, name);
        c->seen[i] = 1;
        return set_key(c, k, value);
    }
    char list[400] = "";
    for (int i = 0; i < NKEYS; i++)
        if (!strcmp(section, keys[i].section)) {
            size_t l = strlen(list);
            snprintf(list + l, sizeof list - l, "%s%s", l ? " " : "", keys[i].name);
        }
    return fail(c, "unknown key '%s' in [%s] (keys: %s)", name, section, list);
}

/* Run inih over the context's input; fills *err with the first problem. */
static int run_parse(parse_ctx *c)
{
    c->at_line_start = 1;
    int rc = ini_parse_stream(reader, c, handler, c);
    if (c->failed)
        return -1;
    if (rc < 0)
        return sf_err_set(c->err, "%s: cannot read", c->name);
    if (rc > 0) {
        c->line = rc;
        fail(c, "syntax error (expected 'key = value' or '[section]')");
        return -1;
    }
    /* A file must say what to render. */
    if (!c->saw_file && !c->saw_synth) {
        c->line = c->line > 0 ? c->line : 1;
        return sf_err_set(c->err, "%s: no volume: give [volume] file = PATH or synthetic = KIND", c->name);
    }
    if (c->saw_file && c->saw_synth)
        return sf_err_set(c->err, "%s: [volume] gives both file and synthetic; choose one", c->name);
    if (!c->saw_alpha)
        return sf_err_set(c->err, "%s: no opacity: give [transfer] alpha = VALUE OPACITY points", c->name);
    if (!c->saw_color)
        return sf_err_set(c->err, "%s: no colour: give [transfer] color = VALUE R G B points", c->name);
    if (c->saw_synth && !c->seen[key_index("volume", "size")])
        return sf_err_set(c->err, "%s: synthetic volume needs [volume] size = X Y Z", c->name);
    if (c->saw_raw_dims != (c->seen[key_index("volume", "raw_type")] != 0))
        return sf_err_set(c->err, "%s: a raw volume needs both raw_dims and raw_type", c->name);
    return sf_scene_validate(c->s, c->err);
}

static void set_source_name(sf_scene *s, const char *src)
{
    snprintf(s->source, sizeof s->source, "%s", src);
}

int sf_scene_parse_string(const char *name, const char *text, const char *base_dir, sf_scene *s, sf_err *err)
{
    scene_builtin(s);
    set_source_name(s, name);
    parse_ctx c = {.name = name, .base_dir = base_dir, .s = s, .err = err, .text = text};
    return run_parse(&c);
}

int sf_scene_load(const char *path, sf_scene *s, sf_err *err)
{
    scene_builtin(s);
    set_source_name(s, path);
    FILE *fp = sf_file_open(path, "scene", err);
    if (!fp)
        return -1;
    char dir[4096];
    snprintf(dir, sizeof dir, "%s", path);
    char *slash = strrchr(dir, '/');
    if (slash)
        *slash = 0;
    else
        snprintf(dir, sizeof dir, ".");
    /* the scene's name defaults to the file's base name without .ini */
    const char *base = strrchr(path, '/') ? strrchr(path, '/') + 1 : path;
    snprintf(s->name, sizeof s->name, "%.*s", (int)strcspn(base, "."), base);
    if (!s->name[0])
        snprintf(s->name, sizeof s->name, "scene");
    parse_ctx c = {.name = path, .base_dir = dir, .s = s, .err = err, .fp = fp};
    int rc = run_parse(&c);
    fclose(fp);
    return rc;
}

int sf_scene_default(sf_scene *s, sf_err *err)
{
    return sf_scene_parse_string("<default scene>", sf_scene_default_text, ".", s, err);
}

int sf_scene_override(sf_scene *s, const char *assignment, sf_err *err)
{
    const char *dot = strchr(assignment, '.'), *eq = strchr(assignment, '=');
    if (!dot || !eq || dot > eq)
        return sf_err_set(err, "--set %s: expected SECTION.KEY=VALUE", assignment);
    char section[64], name[64], value[512];
    if ((size_t)(dot - assignment) >= sizeof section || (size_t)(eq - dot - 1) >= sizeof name ||
        strlen(eq + 1) >= sizeof value)
        return sf_err_set(err, "--set %s: too long", assignment);
    snprintf(section, sizeof section, "%.*s", (int)(dot - assignment), assignment);
    snprintf(name, sizeof name, "%.*s", (int)(eq - dot - 1), dot + 1);
    snprintf(value, sizeof value, "%s", skip_ws(eq + 1));
    char msgname[600];
    snprintf(msgname, sizeof msgname, "--set %s", assignment);
    parse_ctx c = {.name = msgname, .base_dir = ".", .s = s, .err = err};
    /* Transfer points from the command line replace the scene's (first one resets). */
    if (!known_section(section))
        return sf_err_set(err, "%s: unknown section [%s]", msgname, section);
    handler(&c, section, name, value);
    if (c.failed) {
        /* drop the ":0" line number: an override has none */
        char *p = strstr(err ? err->msg : "", ":0: ");
        if (p)
            memmove(p, p + 2, strlen(p + 2) + 1);
        return -1;
    }
    return 0;
}

int sf_scene_open(const char *path, const char *const *sets, int nsets, sf_scene *s, sf_err *err)
{
    if (path ? sf_scene_load(path, s, err) : sf_scene_default(s, err))
        return -1;
    for (int i = 0; i < nsets; i++)
        if (sf_scene_override(s, sets[i], err))
            return -1;
    return sf_scene_validate(s, err);
}

int sf_scene_validate(const sf_scene *s, sf_err *err)
{
    const char *n = s->source;
    if (s->ncolor < 1 || s->nalpha < 1)
        return sf_err_set(err, "%s: the transfer function needs colour and opacity points", n);
    long long nb = (long long)s->grid[0] * s->grid[1] * s->grid[2];
    if (nb > SF_KD_MAX_BLOCKS)
        return sf_err_set(err, "%s: block grid %dx%dx%d has %lld blocks, more than %d", n, s->grid[0], s->grid[1],
                          s->grid[2], nb, SF_KD_MAX_BLOCKS);
    if (s->synth != SF_SCENE_SYNTH_NONE)
        for (int a = 0; a < 3; a++)
            if (s->grid[a] > s->size[a])
                return sf_err_set(err, "%s: block grid %dx%dx%d has more blocks than voxels along %c (%d)", n,
                                  s->grid[0], s->grid[1], s->grid[2], "xyz"[a], s->size[a]);
    double upn = sqrt(s->up[0] * s->up[0] + s->up[1] * s->up[1] + s->up[2] * s->up[2]);
    if (upn < 1e-9)
        return sf_err_set(err, "%s: camera up vector is zero", n);
    if (s->synth == SF_SCENE_SYNTH_NONE && !s->file[0])
        return sf_err_set(err, "%s: no volume", n);
    if (s->mode == SF_MODE_Z && !isfinite(s->isovalue))
        return sf_err_set(err, "%s: [render] mode = isosurface needs an isovalue (the surface's value in the "
                          "volume's units)", n);
    return 0;
}

int sf_scene_format(const sf_scene *s, char *buf, unsigned long len, sf_err *err)
{
    size_t used = 0;
#define PUT(...)                                                                                                   \
    do {                                                                                                           \
        int k_ = snprintf(buf + used, used < len ? len - used : 0, __VA_ARGS__);                                   \
        if (k_ < 0)                                                                                                \
            return -1;                                                                                             \
        used += (size_t)k_;                                                                                        \
    } while (0)
    PUT("[scene]\nname = %s\n\n[volume]\n", s->name);
    if (s->synth != SF_SCENE_SYNTH_NONE)
        PUT("synthetic = %s\nsize = %d %d %d\n", synth_names[s->synth], s->size[0], s->size[1], s->size[2]);
    else
        PUT("file = %s\n", s->file);
    if (s->raw)
        PUT("raw_dims = %d %d %d\nraw_type = %s\nraw_endian = %s\n", s->raw_dims[0], s->raw_dims[1], s->raw_dims[2],
            raw_type_names[s->raw_type], endian_names[s->raw_big_endian]);
    if (s->spacing[0] > 0)
        PUT("spacing = %.17g %.17g %.17g\n", s->spacing[0], s->spacing[1], s->spacing[2]);
    PUT("\n[transfer]\n");
    for (int i = 0; i < s->ncolor; i++)
        PUT("color = %.17g %.17g %.17g %.17g\n", s->color[i].v, s->color[i].r, s->color[i].g, s->color[i].b);
    for (int i = 0; i < s->nalpha; i++)
        PUT("alpha = %.17g %.17g\n", s->alpha[i].v, s->alpha[i].a);
    PUT("gradient_opacity = %s\nclassify = %s\n", s->gradient_opacity ? "on" : "off", classify_names[s->classify_pre]);
    PUT("\n[camera]\nprojection = %s\nazimuth = %.17g\nelevation = %.17g\ndistance = %.17g\nfov = %.17g\n"
        "zoom = %.17g\nup = %.17g %.17g %.17g\n",
        proj_names[s->proj], s->azimuth, s->elevation, s->distance, s->fov, s->zoom, s->up[0], s->up[1], s->up[2]);
    PUT("\n[image]\nwidth = %d\nheight = %d\nbackground = %.17g %.17g %.17g\n", s->width, s->height,
        s->background[0], s->background[1], s->background[2]);
    PUT("\n[render]\nmode = %s\n", mode_names[s->mode]);
    if (isfinite(s->isovalue))
        PUT("isovalue = %.17g\n", s->isovalue);
    PUT("step = %.17g\nearly_termination = %.17g\ninterpolation = %s\nprecision = %s\n"
        "shading = %s\nlight = %.17g %.17g %.17g\nambient = %.17g\ndiffuse = %.17g\nspecular = %.17g\n"
        "shininess = %.17g\nthreads = %d\n",
        s->step, s->early_termination, interp_names[s->trilinear], precision_names[s->precision],
        s->shading ? "on" : "off", s->light[0], s->light[1], s->light[2], s->ambient, s->diffuse, s->specular,
        s->shininess, s->threads);
    PUT("\n[blocks]\ngrid = %d %d %d\n\n[chip]\nW = %d\nround = %d\n", s->grid[0], s->grid[1], s->grid[2], s->w,
        s->round);
#undef PUT
    if (used >= len)
        return sf_err_set(err, "%s: the scene's text is %zu bytes, more than the %lu of the buffer", s->source, used,
                          len);
    /* Only what the reader can read back (a resolved volume path can be long). */
    int max = sf_scene_max_line();
    for (const char *p = buf; *p;) {
        size_t n = strcspn(p, "\n");
        if (n > (size_t)max)
            return sf_err_set(err, "%s: cannot write the scene as text: its line '%.20s...' would be %zu characters, "
                              "longer than the %d a scene file line may have", s->source, p, n, max);
        p += n + (p[n] == '\n');
    }
    return 0;
}

/* ------------------------------------------------------------------------ */
/* The key table as documentation. */

/* The built-in value of key k, as a scene file would spell it ("" when there is none). */
static void default_text(const sf_scene *b, const key_def *k, char *out, size_t len)
{
    const char *base = (const char *)b + k->off;
    out[0] = 0;
    switch (k->kind) {
    case K_INT:
        snprintf(out, len, "%d", *(const int *)base);
        break;
    case K_INT3: {
        const int *v = (const int *)base;
        if (strcmp(k->section, "volume"))
            snprintf(out, len, "%d %d %d", v[0], v[1], v[2]);
        break;
    }
    case K_DOUBLE:
        if (isfinite(*(const double *)base))
            snprintf(out, len, "%g", *(const double *)base);
        break;
    case K_DOUBLE3: {
        const double *v = (const double *)base;
        if (strcmp(k->section, "volume"))
            snprintf(out, len, "%g %g %g", v[0], v[1], v[2]);
        break;
    }
    case K_BOOL:
        snprintf(out, len, "%s", *(const int *)base ? "on" : "off");
        break;
    case K_ENUM:
        snprintf(out, len, "%s", k->enums[*(const int *)base]);
        break;
    case K_NAME:
    case K_SPECIAL:
        break;
    }
}

static void range_text(const key_def *k, char *out, size_t len)
{
    out[0] = 0;
    if (k->kind == K_INT || k->kind == K_INT3)
        snprintf(out, len, "%d..%d", (int)k->min, (int)k->max);
    else if ((k->kind == K_DOUBLE || k->kind == K_DOUBLE3) && k->max < 1e29)
        snprintf(out, len, "%g..%g", k->min, k->max);
}

int sf_scene_keys_markdown(char *buf, size_t len, sf_err *err)
{
    sf_scene b;
    scene_builtin(&b);
    size_t used = 0;
    int n = snprintf(buf, len, "| section | key | range | default | meaning |\n|---|---|---|---|---|\n");
    used = n > 0 ? (size_t)n : 0;
    const char *last = "";
    for (int i = 0; i < NKEYS && used < len; i++) {
        const key_def *k = &keys[i];
        char def[128], range[64], sec[32] = "";
        default_text(&b, k, def, sizeof def);
        range_text(k, range, sizeof range);
        if (strcmp(last, k->section))
            snprintf(sec, sizeof sec, "`[%s]`", k->section);
        last = k->section;
        n = snprintf(buf + used, len - used, "| %s | `%s` | %s | %s%s%s | %s |\n", sec, k->name, range,
                     def[0] ? "`" : "", def, def[0] ? "`" : "", k->doc);
        if (n < 0)
            break;
        used += (size_t)n;
    }
    if (used >= len)
        return sf_err_set(err, "scene keys: the table does not fit in %zu bytes", len);
    return 0;
}
