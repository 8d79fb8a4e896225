# render.mk — the ray caster (renderer/sf_render.h): its tests and its benchmark.
# The library sources (renderer/*.c) are picked up by mk/common.mk.

RENDER_TESTS := test_render test_render_units test_render_quad

.PHONY: test-render bench-render
TESTS += test-render
# Both programs run even when the first fails, so one run shows every FAIL line.
test-render: $(RENDER_TESTS:%=$(BUILD)/tests/%)
	@rc=0; for t in $(RENDER_TESTS); do $(BUILD)/tests/$$t || rc=1; done; exit $$rc
HELP_LINES += "make test-render                ray caster: decomposition exact, interpolation, threads, quantization, quads = one ray"

# The benchmark: 256^3 synthetic volumes and the CT head into 512x512 (docs/renderer.md).
BENCH_RENDER_ARGS ?=
bench-render: $(BIN)/semiframe-benchrender
	nice $(BIN)/semiframe-benchrender --data $(SHARED_DATA) $(BENCH_RENDER_ARGS)
HELP_LINES += "make bench-render               ms/frame and samples/s of the ray caster, 256^3 -> 512x512"

# Lint: the ray caster's sources also pass -Wpedantic -Wconversion (syntax only, fast).
RENDER_SRCS := $(addprefix renderer/,tf.c camera.c block.c raycast.c render_blocks.c quantize.c fcomposite.c sf_resample.c \
		benchrender_main.c)
.PHONY: lint-render
LINT_TARGETS += lint-render
lint-render: | deps-c
	@for f in $(RENDER_SRCS); do $(CC) $(CFLAGS) -Wpedantic -Wconversion -Wno-sign-conversion -fsyntax-only $$f || exit 1; done
	@echo "lint-render: $(words $(RENDER_SRCS)) files clean (-Wall -Wextra -Wpedantic -Wconversion)"

# The ray loop and the block copy are the renderer's hot code: -O3 (later flags win)
# buys ~10 % per frame there (docs/renderer.md, "Performance"). Same results: no
# -ffast-math, IEEE double throughout.
$(addprefix $(BUILD)/obj/renderer/,raycast.o block.o render_blocks.o camera.o tf.o): CFLAGS += -O3
# sqrt() inline (no errno to set: the results are the same; errno is never read).
$(BUILD)/obj/renderer/raycast.o: CFLAGS += -fno-math-errno -fno-tree-slp-vectorize
