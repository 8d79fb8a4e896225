/* fuzz_stream.c — libFuzzer target for the semiframe stream decoder (cmodel/sf_frame.c).
 *
 * Feeds arbitrary bytes to sf_stream_decode. Beyond "no crash, no leak, no UB"
 * (ASan+UBSan do that), it checks the decoder's contract:
 *   - failure leaves a one-line message naming the input, and a zeroed frame;
 *   - success gives a frame whose shape is in range and whose every lane is <= 2^W-1,
 *     and re-encoding it reproduces the input (reserved header bytes aside), so the
 *     decoder accepts exactly what the encoder writes.
 * A violated contract aborts, which libFuzzer reports as a crash with the input saved.
 */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fuzz_common.h"
#include "sf_frame.h"

/* Header bytes the decoder is allowed to ignore (DESIGN: reserved, written as 0). */
static int reserved_byte(size_t i) { return (i >= 22 && i < 24) || (i >= 52 && i < 64); }

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    sf_frame f;
    sf_err err;
    err.msg[0] = '\0';
    if (sf_stream_decode("fuzz.sfs", data, size, &f, &err) != 0) {
        fuzz_check_message(&err, "fuzz.sfs");
        fuzz_require(f.px == NULL, "failed decode left pixels allocated");
        return 0;
    }
    fuzz_require(f.width >= 1 && f.height >= 1 && f.width <= SF_FRAME_MAX_DIM && f.height <= SF_FRAME_MAX_DIM,
                 "decoded frame has an out-of-range size");
    fuzz_require(f.w >= SF_W_MIN && f.w <= SF_W_MAX, "decoded frame has an out-of-range W");
    fuzz_require(f.mode == SF_MODE_VOLUME || f.mode == SF_MODE_Z, "decoded frame has a bad mode");
    size_t nl = sf_frame_pixels(&f) * SF_LANES;
    for (size_t i = 0; i < nl; i++)
        fuzz_require(f.px[i] <= sf_max(f.w), "decoded lane above 2^W-1");
#ifdef FUZZ_CANARY
    /* Planted bug (build/fuzz/canary_stream only): one lane past the end is read when
     * the block id is 0x5346, a value no seed has; the smoke test requires the fuzzer
     * to find it, proving the harness reports what ASan sees. */
    if (f.block == 0x5346 && f.px[nl] == 0)
        fprintf(stderr, "unreachable\n");
#endif

    size_t n = sf_stream_size(&f);
    fuzz_require(n == size, "decoded a stream whose size differs from the input");
    unsigned char *buf = malloc(n);
    fuzz_require(buf != NULL, "out of memory re-encoding");
    fuzz_require(sf_stream_encode(&f, buf, n, &err) == 0, "re-encoding a decoded frame failed");
    for (size_t i = 0; i < n; i++)
        if (!reserved_byte(i) && buf[i] != data[i]) {
            fprintf(stderr, "fuzz_stream: byte %zu re-encodes as 0x%02x, input had 0x%02x\n", i, buf[i], data[i]);
            abort();
        }
    free(buf);
    sf_frame_free(&f);
    return 0;
}
