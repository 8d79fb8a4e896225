/* volume_dicom_guard.c — the walk over a DICOM file's elements that runs before GDCM
 * sees the bytes (docs/volumes.md, "DICOM"). GDCM allocates each element's value from
 * the length the file declares, before reading it, and recurses into sequences as
 * deep as they nest: a 1 KB file claiming a 1 GB element costs 1 GB. So every length
 * is checked here against the bytes that remain (at every nesting level, sequences
 * and items of defined or undefined length, encapsulated pixel fragments), nesting is
 * limited, and the Pixel Data's size is reported so the caller can check the image
 * size the header claims against it before anything is decoded.
 *
 * Only Part 10 files: 128-byte preamble, "DICM", the file meta group (explicit VR
 * little-endian), then the data set in the transfer syntax it names: implicit VR
 * little-endian, explicit VR big-endian, or explicit VR little-endian (every other
 * syntax, the compressed ones included). A deflated data set is refused (its lengths
 * cannot be checked without inflating it).
 */
#include "volume_priv.h"

#include <stdint.h>
#include <stdio.h>
#include <string.h>

#define MAX_DEPTH 16

typedef struct walk {
    const char *name;
    const unsigned char *b;
    size_t len;
    int implicit, big;
    sf_dicom_layout *out;
    sf_err *err;
} walk;

static unsigned rd16(const walk *w, size_t p, int big)
{
    return big ? (unsigned)w->b[p] << 8 | w->b[p + 1] : (unsigned)w->b[p + 1] << 8 | w->b[p];
}

static uint32_t rd32(const walk *w, size_t p, int big)
{
    const unsigned char *q = w->b + p;
    return big ? (uint32_t)q[0] << 24 | (uint32_t)q[1] << 16 | (uint32_t)q[2] << 8 | q[3]
               : (uint32_t)q[3] << 24 | (uint32_t)q[2] << 16 | (uint32_t)q[1] << 8 | q[0];
}

static int long_vr(const unsigned char *vr)
{
    static const char *const l[] = {"OB", "OD", "OF", "OL", "OV", "OW", "SQ", "UC", "UN", "UR", "UT", "SV", "UV"};
    for (size_t i = 0; i < sizeof l / sizeof l[0]; i++)
        if (vr[0] == l[i][0] && vr[1] == l[i][1])
            return 1;
    return 0;
}

/* The value representations of PS3.5 (GDCM reads anything else its own way). */
static int known_vr(const unsigned char *vr)
{
    static const char k[] = "AEASATCSDADSDTFLFDISLOLTOBODOFOLOVOWPNSHSLSQSSSTSVTMUCUIULUNURUSUTUV";
    for (size_t i = 0; i + 1 < sizeof k; i += 2)
        if (vr[0] == k[i] && vr[1] == k[i + 1])
            return 1;
    return 0;
}

/* Bytes per value of the binary VRs (0: text or opaque). */
static int vr_unit(const unsigned char *vr)
{
    static const struct { char vr[3]; int n; } u[] = {{"US", 2}, {"SS", 2}, {"UL", 4}, {"SL", 4}, {"FL", 4},
                                                      {"FD", 8}, {"AT", 4}, {"SV", 8}, {"UV", 8}, {"OW", 2},
                                                      {"OF", 4}, {"OD", 8}, {"OL", 4}, {"OV", 8}};
    for (size_t i = 0; i < sizeof u / sizeof u[0]; i++)
        if (vr[0] == u[i].vr[0] && vr[1] == u[i].vr[1])
            return u[i].n;
    return 0;
}

/* The tags GDCM's image reading and this reader interpret, with their dictionary VR
 * and the most values they may hold: GDCM asserts (and aborts) on a VR or a count
 * that disagrees, so such a file is refused first. */
static const struct known_tag {
    unsigned g, e;
    char vr[3];
    int vm;
} known_tags[] = {
    {0x0008, 0x0016, "UI", 1}, {0x0008, 0x0060, "CS", 1}, {0x0018, 0x0050, "DS", 1}, {0x0018, 0x0088, "DS", 1},
    {0x0018, 0x1164, "DS", 2}, {0x0020, 0x000e, "UI", 1}, {0x0020, 0x0013, "IS", 1}, {0x0020, 0x0032, "DS", 3},
    {0x0020, 0x0037, "DS", 6}, {0x0028, 0x0002, "US", 1}, {0x0028, 0x0004, "CS", 1}, {0x0028, 0x0006, "US", 1},
    {0x0028, 0x0008, "IS", 1}, {0x0028, 0x0010, "US", 1}, {0x0028, 0x0011, "US", 1}, {0x0028, 0x0030, "DS", 2},
    {0x0028, 0x0034, "IS", 2}, {0x0028, 0x0100, "US", 1}, {0x0028, 0x0101, "US", 1}, {0x0028, 0x0102, "US", 1},
    {0x0028, 0x0103, "US", 1}, {0x0028, 0x1050, "DS", 16}, {0x0028, 0x1051, "DS", 16}, {0x0028, 0x1052, "DS", 1},
    {0x0028, 0x1053, "DS", 1}, {0x0028, 0x1054, "LO", 1}, {0x3004, 0x000e, "DS", 1}, {0x0054, 0x0081, "US", 1},
};

static const struct known_tag *find_tag(unsigned g, unsigned e)
{
    for (size_t i = 0; i < sizeof known_tags / sizeof known_tags[0]; i++)
        if (known_tags[i].g == g && known_tags[i].e == e)
            return &known_tags[i];
    return NULL;
}

static int fail(const walk *w, size_t pos, const char *what)
{
    return sf_err_set(w->err, "%s: malformed DICOM at byte %zu: %s", w->name, pos, what);
}

static int elements(walk *w, size_t pos, size_t end, int depth, int until_delim, size_t *stop);

/* Items of a sequence in [pos, end) (end = w->len when the length is undefined: then
 * a sequence delimiter ends it). Sequence items always use implicit-style headers. */
static int items(walk *w, size_t pos, size_t end, int depth, int undefined, int big, size_t *stop)
{
    if (depth > MAX_DEPTH)
        return fail(w, pos, "sequences nested more than 16 deep");
    for (;;) {
        if (!undefined && pos == end) {
            *stop = pos;
            return 0;
        }
        if (end - pos < 8)
            return fail(w, pos, "truncated sequence item");
        unsigned g = rd16(w, pos, big), e = rd16(w, pos + 2, big);
        uint32_t l = rd32(w, pos + 4, big);
        pos += 8;
        if (g == 0xfffe && e == 0xe0dd) {
            if (!undefined)
                return fail(w, pos - 8, "sequence delimiter in a sequence of defined length");
            *stop = pos;
            return 0;
        }
        if (g != 0xfffe || e != 0xe000)
            return fail(w, pos - 8, "expected a sequence item");
        if (l == 0xffffffffu) {
            if (elements(w, pos, end, depth + 1, 1, &pos))
                return -1;
        } else {
            if (l > end - pos)
                return fail(w, pos - 8, "a sequence item claims more bytes than remain");
            size_t s;
            if (elements(w, pos, pos + l, depth + 1, 0, &s))
                return -1;
            pos += l;
        }
    }
}

/* Encapsulated pixel data: items (the offset table, then fragments) up to a sequence
 * delimiter; their lengths add up to the compressed size. */
static int fragments(walk *w, size_t pos, size_t *stop)
{
    for (;;) {
        if (w->len - pos < 8)
            return fail(w, pos, "truncated encapsulated pixel data");
        unsigned g = rd16(w, pos, w->big), e = rd16(w, pos + 2, w->big);
        uint32_t l = rd32(w, pos + 4, w->big);
        pos += 8;
        if (g == 0xfffe && e == 0xe0dd) {
            *stop = pos;
            return 0;
        }
        if (g != 0xfffe || e != 0xe000 || l == 0xffffffffu)
            return fail(w, pos - 8, "expected a pixel data fragment");
        if (l > w->len - pos)
            return fail(w, pos - 8, "a pixel data fragment claims more bytes than remain");
        w->out->pixel_bytes += l;
        pos += l;
    }
}

/* One data element as its header gives it. */
typedef struct elem {
    size_t at;                   /* its first byte */
    unsigned g, e;               /* its tag */
    const struct known_tag *kt;  /* its dictionary entry, or NULL */
    const unsigned char *vr;     /* the explicit VR, else the dictionary's, else NULL */
    int sq, un;                  /* an explicit VR of SQ / UN */
    uint32_t l;                  /* the value length (0xffffffff: undefined) */
} elem;

/* The VR (explicit: checked against the dictionary) and the value length of el,
 * whose tag ends at *pos; *pos moves to the value. */
static int vr_and_length(walk *w, size_t *pos, size_t end, elem *el)
{
    el->kt = find_tag(el->g, el->e);
    el->vr = el->kt ? (const unsigned char *)el->kt->vr : NULL;
    if (w->implicit) {
        el->l = rd32(w, *pos, w->big);
        *pos += 4;
        return 0;
    }
    const unsigned char *b = w->b + *pos;
    if (el->kt && (b[0] != el->kt->vr[0] || b[1] != el->kt->vr[1]))
        return sf_err_set(w->err, "%s: malformed DICOM at byte %zu: (%04X,%04X) has VR '%c%c', the "
                          "dictionary's is %s", w->name, el->at, el->g, el->e, b[0] >= 32 && b[0] < 127 ? b[0] : '?',
                          b[1] >= 32 && b[1] < 127 ? b[1] : '?', el->kt->vr);
    el->vr = b;
    if (!known_vr(b))
        return fail(w, el->at, "an unknown value representation");
    el->sq = b[0] == 'S' && b[1] == 'Q';
    el->un = b[0] == 'U' && b[1] == 'N';
    if (long_vr(b)) {
        if (end - *pos < 8)
            return fail(w, el->at, "truncated element header");
        el->l = rd32(w, *pos + 4, w->big);
        *pos += 8;
    } else {
        el->l = rd16(w, *pos + 2, w->big);
        *pos += 4;
    }
    return 0;
}

/* The items of a sequence in [pos, end) (undefined: up to its delimiter); a UN
 * element's items are read as implicit-VR little-endian. */
static int sequence(walk *w, size_t pos, size_t end, int depth, int undefined, int un, size_t *stop)
{
    int big = w->big, imp = w->implicit;
    if (un)
        w->implicit = 1, w->big = 0;
    int rc = items(w, pos, end, depth, undefined, w->big, stop);
    w->implicit = imp, w->big = big;
    return rc;
}

/* An element of undefined length whose value starts at *pos: encapsulated pixel
 * data or a sequence; *pos moves past it. */
static int undefined_length(walk *w, size_t *pos, int depth, int pixel, const elem *el)
{
    if (pixel) {
        w->out->encapsulated = 1;
        w->out->have_pixels = 1;
        return fragments(w, *pos, pos);
    }
    /* UN of undefined length is an implicit-VR little-endian sequence. */
    if (el->sq || el->un || w->implicit)
        return sequence(w, *pos, w->len, depth + 1, 1, el->un, pos);
    return fail(w, el->at, "an undefined length on an element that is not a sequence");
}

/* A value of known VR at pos: a whole number of binary values, and no more values
 * than the dictionary allows. */
static int check_values(const walk *w, size_t pos, const elem *el)
{
    if (!el->vr)
        return 0;
    int unit = vr_unit(el->vr);
    if (unit && el->l % (uint32_t)unit)
        return fail(w, el->at, "a binary value whose length is not a whole number of values");
    if (el->kt) {
        int vm = unit ? (int)(el->l / (uint32_t)unit) : 1;
        if (!unit)
            for (uint32_t i = 0; i < el->l; i++)
                vm += w->b[pos + i] == '\\';
        if (el->l && vm > el->kt->vm)
            return sf_err_set(w->err, "%s: malformed DICOM at byte %zu: (%04X,%04X) holds %d values, at most "
                              "%d expected", w->name, el->at, el->g, el->e, vm, el->kt->vm);
    }
    return 0;
}

static int elements(walk *w, size_t pos, size_t end, int depth, int until_delim, size_t *stop)
{
    if (depth > MAX_DEPTH)
        return fail(w, pos, "items nested more than 16 deep");
    while (pos < end) {
        elem el = {.at = pos};
        if (end - pos < 8)
            return fail(w, pos, "truncated element header");
        el.g = rd16(w, pos, w->big), el.e = rd16(w, pos + 2, w->big);
        pos += 4;
        if (el.g == 0xfffe) {
            uint32_t l = rd32(w, pos, w->big);
            if (el.e == 0xe00d && until_delim && l == 0) {
                *stop = pos + 4;
                return 0;
            }
            return fail(w, el.at, "unexpected item or delimiter tag");
        }
        if (vr_and_length(w, &pos, end, &el))
            return -1;
        int pixel = el.g == 0x7fe0 && el.e == 0x0010 && depth == 0;
        if (el.l == 0xffffffffu) {
            if (undefined_length(w, &pos, depth, pixel, &el))
                return -1;
            continue;
        }
        uint32_t l = el.l;
        if (l > end - pos)
            return sf_err_set(w->err, "%s: malformed DICOM at byte %zu: element (%04X,%04X) claims %lu bytes, %zu "
                              "remain", w->name, el.at, el.g, el.e, (unsigned long)l, end - pos);
        if (check_values(w, pos, &el))
            return -1;
        int sq = el.sq, un = el.un;
        int looks_seq = l >= 8 && rd16(w, pos, sq ? w->big : 0) == 0xfffe && rd16(w, pos + 2, sq ? w->big : 0) == 0xe000;
        if (sq || ((w->implicit || un) && looks_seq)) {
            /* A sequence, or what GDCM may read as one (implicit VR, UN). */
            size_t s;
            if (sequence(w, pos, pos + l, depth + 1, 0, un, &s))
                return -1;
        }
        if (pixel) {
            w->out->have_pixels = 1;
            w->out->pixel_bytes = l;
            w->out->pixel_offset = pos;
        }
        pos += l;
    }
    if (until_delim)
        return fail(w, pos, "an item of undefined length without its delimiter");
    *stop = pos;
    return 0;
}

int sf_dicom_guard(const char *name, const void *buf, size_t len, sf_dicom_layout *out, sf_err *err)
{
    memset(out, 0, sizeof *out);
    walk w = {name, buf, len, 0, 0, out, err};
    if (len < 132 || memcmp(w.b + 128, "DICM", 4))
        return sf_err_set(err, "%s: not a DICOM file ('DICM' at byte 128 is missing)", name);
    /* The file meta group: explicit VR little-endian, group 0002. */
    size_t pos = 132;
    char ts[68] = "";
    while (len - pos >= 8 && rd16(&w, pos, 0) == 0x0002) {
        unsigned e = rd16(&w, pos + 2, 0);
        const unsigned char *vr = w.b + pos + 4;
        if (!known_vr(vr) || (vr[0] == 'S' && vr[1] == 'Q'))
            return fail(&w, pos, "a file meta element without a known value representation (or a sequence)");
        uint32_t l;
        size_t v;
        if (long_vr(vr)) {
            if (len - pos < 12)
                return fail(&w, pos, "truncated file meta element");
            l = rd32(&w, pos + 8, 0);
            v = pos + 12;
        } else {
            l = rd16(&w, pos + 6, 0);
            v = pos + 8;
        }
        if (l == 0xffffffffu || l > len - v)
            return fail(&w, pos, "a file meta element claims more bytes than remain");
        if (e == 0x0010) {
            size_t n = l < sizeof ts - 1 ? l : sizeof ts - 1;
            memcpy(ts, w.b + v, n);
            ts[n] = '\0';
            while (n && (ts[n - 1] == '\0' || ts[n - 1] == ' '))
                ts[--n] = '\0';
        }
        pos = v + l;
    }
    if (!ts[0])
        return sf_err_set(err, "%s: the file meta group names no transfer syntax (0002,0010)", name);
    if (len - pos < 8)
        return sf_err_set(err, "%s: truncated data: no data set after the file meta group", name);
    snprintf(out->syntax, sizeof out->syntax, "%s", ts);
    if (!strcmp(ts, "1.2.840.10008.1.2.1.99"))
        return sf_err_set(err, "%s: the deflated transfer syntax is not supported", name);
    w.implicit = !strcmp(ts, "1.2.840.10008.1.2");
    w.big = !strcmp(ts, "1.2.840.10008.1.2.2");
    out->big_endian = w.big;
    size_t stop;
    if (elements(&w, pos, len, 0, 0, &stop))
        return -1;
    return 0;
}
