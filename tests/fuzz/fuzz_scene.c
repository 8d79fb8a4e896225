/* fuzz_scene.c — libFuzzer target for the scene parser (scene/sf_scene.c, inih).
 *
 * The input is the text of a scene file. Contract: failure = one line naming the
 * input ("fuzz.ini:<line>: ..."); success = the scene validates or fails
 * validation with such a line, and a scene that parses and validates survives a
 * round trip through its text form (sf_scene_format, parsed again, formats to the
 * same text): what the program writes it can read back. sf_scene_format may refuse
 * only a scene it could not write readably (a resolved volume path that makes the
 * "file = " line longer than sf_scene_max_line), and then with one line naming
 * the input.
 * The parser never opens the volume file; base_dir is a directory that does not
 * exist all the same. The formatted text holds paths already resolved (relative to
 * the working directory), so the round trip re-parses it with base_dir ".".
 */
#include "fuzz_common.h"
#include "sf_scene.h"

static char text1[1 << 16], text2[1 << 16];

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char *txt = malloc(size + 1);
    fuzz_require(txt != NULL, "out of memory");
    memcpy(txt, data, size);
    txt[size] = '\0';
    static sf_scene s, t; /* large; static keeps them off the fuzzer's stack */
    sf_err err;
    err.msg[0] = '\0';
    int rc = sf_scene_parse_string("fuzz.ini", txt, "/nonexistent-fuzz-dir", &s, &err);
    free(txt);
    if (rc != 0) {
        fuzz_check_message(&err, "fuzz.ini");
        return 0;
    }
    err.msg[0] = '\0';
    if (sf_scene_validate(&s, &err) != 0) {
        fuzz_require(err.msg[0] != '\0' && strchr(err.msg, '\n') == NULL, "validation failure without a one-line message");
        return 0;
    }
    err.msg[0] = '\0';
    if (sf_scene_format(&s, text1, sizeof text1, &err) != 0) {
        /* Every other line is bounded (name: 63 characters, numbers: %.17g); a
         * relative path that fits its line can outgrow it once resolved. */
        fuzz_check_message(&err, "fuzz.ini");
        fuzz_require(s.synth == SF_SCENE_SYNTH_NONE &&
                         strlen("file = ") + strlen(s.file) > (size_t)sf_scene_max_line(),
                     "sf_scene_format refused a scene whose every line fits the reader");
        return 0;
    }
    err.msg[0] = '\0';
    if (sf_scene_parse_string("fuzz-roundtrip.ini", text1, ".", &t, &err) != 0) {
        fprintf(stderr, "fuzz_scene: the formatted scene does not parse: %s\n---\n%s", err.msg, text1);
        abort();
    }
    fuzz_require(sf_scene_format(&t, text2, sizeof text2, &err) == 0, "formatting the re-parsed scene failed");
    if (strcmp(text1, text2) != 0) {
        fprintf(stderr, "fuzz_scene: round trip changed the scene:\n---\n%s---\n%s", text1, text2);
        abort();
    }
    return 0;
}
