/* fuzz_vectors.c — libFuzzer target for the vector-set reader (vectors/sf_vec.c).
 *
 * The input is the three files of a set, meta.txt, in.hex and exp.hex, separated by a
 * 0xff byte (which no file of a set may contain). Beyond "no crash, no leak, no UB",
 * it checks the reader's contract:
 *   - failure leaves one line naming the set;
 *   - success gives parameters in range, a tree of N leaves with N-1 chips, IN/OUT
 *     lists with every port of the kind, at least one cycle and no more output
 *     handshakes than cycles, and the same answer when the
 *     files come with "\r\n" line ends instead of "\n" (both are accepted).
 * A violated contract aborts, which libFuzzer reports as a crash with the input saved.
 */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fuzz_common.h"
#include "sf_vec.h"

/* part k of data split at 0xff bytes (an absent part is empty) */
static void part(const uint8_t *data, size_t size, int k, const char **p, size_t *n)
{
    size_t s = 0;
    for (int i = 0; i < k; i++) {
        const uint8_t *q = memchr(data + s, 0xff, size - s);
        if (!q) {
            *p = "";
            *n = 0;
            return;
        }
        s = (size_t)(q - data) + 1;
    }
    const uint8_t *q = memchr(data + s, 0xff, size - s);
    *p = (const char *)data + s;
    *n = (q ? (size_t)(q - data) : size) - s;
}

/* a copy of [p, p + n) with every "\n" written as "\r\n" */
static char *crlf(const char *p, size_t n, size_t *out_n)
{
    char *o = malloc(2 * n + 1);
    fuzz_require(o != NULL, "out of memory");
    size_t k = 0;
    for (size_t i = 0; i < n; i++) {
        if (p[i] == '\n' && (i == 0 || p[i - 1] != '\r'))
            o[k++] = '\r';
        o[k++] = p[i];
    }
    *out_n = k;
    return o;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    const char *f[3];
    size_t n[3];
    for (int k = 0; k < 3; k++)
        part(data, size, k, &f[k], &n[k]);
    sf_vec_info v;
    sf_err err;
    err.msg[0] = '\0';
    if (sf_vec_parse("fuzzset", f[0], n[0], f[1], n[1], f[2], n[2], &v, &err) != 0) {
        fuzz_check_message(&err, "fuzzset");
        return 0;
    }
    fuzz_require(v.w >= 8 && v.w <= 24 && (v.round == 0 || v.round == 1), "W or ROUND out of range");
    fuzz_require(v.cycles >= 1 && v.cycles <= SF_VEC_MAX_CYCLES, "CYCLES out of range");
    fuzz_require(v.beats_out >= 0 && v.beats_out <= v.cycles, "more output handshakes than cycles");
    fuzz_require(v.tag_w >= 1 && v.tag_w <= 16, "TAG_W out of range");
    if (v.tree) {
        fuzz_require(v.n >= 1 && v.nc == v.n - 1, "a tree set without N-1 chips");
        fuzz_require(v.leaf_tu > 3 + v.tag_w && v.leaf_tu <= 64, "LEAF_TU out of range");
        fuzz_require(v.in_fields == 4 * v.n + 2 && v.out_fields == v.n + 7 + 3 * v.nc,
                     "a tree set's IN/OUT lists without every port");
    } else {
        fuzz_require(v.mul_levels >= 1 && v.n == 0 && v.nc == 0, "a chip set with tree fields");
        fuzz_require(3 + v.tag_w + v.pass_w <= 64, "a chip tuser of more than 64 bits");
        fuzz_require(v.in_fields == 10 && v.out_fields == 9, "a chip set's IN/OUT lists without every port");
    }
    /* the same set with CRLF line ends reads the same */
    char *c[3];
    size_t cn[3];
    for (int k = 0; k < 3; k++)
        c[k] = crlf(f[k], n[k], &cn[k]);
    sf_vec_info w;
    int rc = sf_vec_parse("fuzzset", c[0], cn[0], c[1], cn[1], c[2], cn[2], &w, &err);
    for (int k = 0; k < 3; k++)
        free(c[k]);
    fuzz_require(rc == 0 && !memcmp(&v, &w, sizeof v), "CRLF line ends read differently");
    return 0;
}
