/* sf_scene.h — a scene: everything `semiframe render` and `make sim` need to know
 * (docs/sim.md, "Scene files").
 *
 * A scene is read from an INI file (inih) or taken from the default scene built
 * into the program (a synthetic volume, no file needed). Parameters have one
 * source: the scene says W, ROUND, the block grid and the mode; the renderer, the
 * tree generator, the Verilator harness and the report all read them from here.
 *
 * Every problem is an error naming the file and line ("scenes/x.ini:12: ..."):
 * an unknown section or key, a value that does not parse or is out of range, a
 * key given twice. Nothing is clamped silently.
 */
#ifndef SF_SCENE_H
#define SF_SCENE_H

#include <stddef.h>

#include "sf_arith.h"
#include "sf_err.h"

#define SF_SCENE_MAX_POINTS 64
#define SF_SCENE_MAX_DIM 1024    /* synthetic volume edge, voxels */
#define SF_SCENE_MAX_IMAGE 4096  /* image edge, pixels */
#define SF_SCENE_MAX_THREADS 256

typedef enum { SF_SCENE_SYNTH_NONE = 0, SF_SCENE_SYNTH_ML, SF_SCENE_SYNTH_SHEPP, SF_SCENE_SYNTH_SHELLS,
               SF_SCENE_SYNTH_RAMP } sf_scene_synth;

typedef enum { SF_SCENE_PARALLEL = 0, SF_SCENE_PERSPECTIVE = 1 } sf_scene_proj;
typedef enum { SF_SCENE_RAW_U8, SF_SCENE_RAW_U16, SF_SCENE_RAW_I16, SF_SCENE_RAW_F32 } sf_scene_raw_type;

/* One control point of a piecewise-linear transfer function over the scalar value. */
typedef struct sf_scene_color_pt { double v, r, g, b; } sf_scene_color_pt;
typedef struct sf_scene_alpha_pt { double v, a; } sf_scene_alpha_pt;

typedef struct sf_scene {
    char name[64];        /* [scene] name: output directory sim/out/<name>/ */
    char source[4096];    /* file the scene came from, or "<default scene>" */

    /* [volume] either file, or synthetic + size */
    char file[4096];      /* resolved path ("" for synthetic) */
    sf_scene_synth synth;
    int size[3];          /* synthetic volume voxels */
    int raw;              /* file is raw: raw_dims and raw_type given */
    int raw_dims[3];
    sf_scene_raw_type raw_type;
    int raw_big_endian;
    double spacing[3];    /* override (0 = from the file / 1 for synthetic) */

    /* [transfer] piecewise-linear colour and opacity over the scalar value */
    int ncolor, nalpha;
    sf_scene_color_pt color[SF_SCENE_MAX_POINTS];
    sf_scene_alpha_pt alpha[SF_SCENE_MAX_POINTS];
    int gradient_opacity; /* Levoy: opacity scaled by gradient magnitude */
    int classify_pre;     /* classify voxels before interpolation */

    /* [camera] */
    sf_scene_proj proj;
    double azimuth, elevation; /* degrees: orbit position of the eye around the volume centre */
    double distance;      /* perspective: eye distance from the centre, in volume diagonals */
    double fov;           /* perspective: vertical field of view, degrees */
    double zoom;          /* > 1 magnifies (parallel: the volume diagonal fills the image at 1) */
    double up[3];         /* up vector, world coordinates */
    int width, height;    /* [image] */

    /* [render] */
    sf_mode mode;
    double isovalue;      /* isosurface mode */
    double step;          /* sample spacing along a ray, voxels */
    double early_termination; /* stop a ray when T falls below this (0 = never) */
    int trilinear;        /* 1 trilinear, 0 nearest */
    int precision;        /* sf_precision: 0 double, 1 single */
    int shading;          /* Blinn-Phong on/off */
    double light[3];      /* direction towards the light, camera-relative: x right, y up,
                             z towards the viewer; 0 0 0 = headlight */
    double ambient, diffuse, specular, shininess;
    int threads;
    double background[3]; /* display background colour, [0,1] */

    /* [blocks] and [chip] */
    int grid[3];
    int w;                /* lane width W */
    int round;            /* 1 = correctly rounded sf_mul, 0 = truncating */
} sf_scene;

/* The scene built into the program (its text is also scenes/default.ini; a test
 * checks the two agree). */
extern const char sf_scene_default_text[];

/* Parse an INI file into *s (starting from the built-in defaults for keys a file
 * leaves out). Relative volume paths are taken relative to the scene file's
 * directory; a path starting "$SHARED_DATA/" is taken from the SHARED_DATA
 * environment variable (default ../shared/data). Fails with "<file>:<line>: ..." */
int sf_scene_load(const char *path, sf_scene *s, sf_err *err);
/* The same for text in memory; name is used in messages and base_dir for paths. */
int sf_scene_parse_string(const char *name, const char *text, const char *base_dir, sf_scene *s, sf_err *err);
/* The default scene. */
int sf_scene_default(sf_scene *s, sf_err *err);

/* Overrides from a command line ("--set image.width=64"), checked like a file value.
 * section.key=value; fails naming the override. The cross-field checks
 * (sf_scene_validate) are the caller's, after the last override. */
int sf_scene_override(sf_scene *s, const char *assignment, sf_err *err);

/* What every program does with its scene arguments: the file at path (NULL: the
 * built-in scene), then the overrides in order, then sf_scene_validate. */
int sf_scene_open(const char *path, const char *const *sets, int nsets, sf_scene *s, sf_err *err);

/* Cross-field checks run after loading and after overrides (volume given once,
 * control points sorted, ...). */
int sf_scene_validate(const sf_scene *s, sf_err *err);

/* Text form of the scene (every key, INI syntax), for reports and --print-scene:
 * text that sf_scene_parse_string reads back to the same scene. Fails naming the
 * scene's source when the text does not fit in len bytes, or when a line would be
 * longer than the reader accepts (sf_scene_max_line; a long resolved volume path). */
int sf_scene_format(const sf_scene *s, char *buf, unsigned long len, sf_err *err);

/* The longest scene file line the reader accepts, in characters without the line
 * end (inih's line buffer less two: 198 with Debian's libinih). A longer line is an
 * error "FILE:LINE: line longer than N characters", not two lines. */
int sf_scene_max_line(void);

const char *sf_scene_synth_name(sf_scene_synth k);

/* Every key of a scene file as a Markdown table (section, key, range, built-in default,
 * meaning): the table of docs/sim.md, which test-scene checks against this. */
int sf_scene_keys_markdown(char *buf, size_t len, sf_err *err);

#endif
