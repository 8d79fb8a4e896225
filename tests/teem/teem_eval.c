/* teem_eval.c — teem's NRRD reader (libteem, nrrdLoad / nrrdRead) on the inputs the
 * project's own reader is judged on, for the evaluation in docs/volumes.md ("teem").
 * Not part of the build or of any program: tests/teem/eval_teem.sh compiles it twice,
 * as a command (`teem_eval FILE`: exit 0 and one line of what was read, or exit 1 and
 * teem's biff message) and, with -DTEEM_FUZZ, as a libFuzzer target over nrrdRead on
 * an in-memory FILE (attached data; the fuzzer runs in a scratch directory). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <teem/biff.h>
#include <teem/nrrd.h>

#ifdef TEEM_FUZZ
#include <stdint.h>
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    FILE *f = fmemopen((void *)data, size, "rb");
    if (!f)
        return 0;
    Nrrd *n = nrrdNew();
    NrrdIoState *nio = nrrdIoStateNew();
    if (nrrdRead(n, f, nio))
        free(biffGetDone(NRRD));
    fclose(f);
    nrrdIoStateNix(nio);
    nrrdNuke(n);
    return 0;
}
#else
int main(int argc, char **argv)
{
    if (argc != 2) {
        fprintf(stderr, "usage: teem_eval FILE.nrrd\n");
        return 2;
    }
    Nrrd *n = nrrdNew();
    if (nrrdLoad(n, argv[1], NULL)) {
        char *e = biffGetDone(NRRD);
        fprintf(stderr, "%s", e);
        free(e);
        nrrdNuke(n);
        return 1;
    }
    double sum = 0;
    size_t nv = nrrdElementNumber(n);
    for (size_t i = 0; i < nv; i++)
        sum += nrrdDLookup[n->type](n->data, i);
    printf("dim %u sizes", n->dim);
    for (unsigned a = 0; a < n->dim; a++)
        printf(" %zu", n->axis[a].size);
    printf(" type %s sum %.17g\n", airEnumStr(nrrdType, n->type), sum);
    nrrdNuke(n);
    return 0;
}
#endif
