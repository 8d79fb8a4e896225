# mk/renderer.mk — the ray caster (renderer/, docs/renderer.md): its tests, lint and
# benchmark.

RENDER_TESTS := test_render test_render_units test_render_quad test_render_single test_render_stats test_extremes_render
$(foreach t,$(RENDER_TESTS),$(eval $(call C_TEST,$(t),renderer)))

.PHONY: test-render test-extremes-render bench-render lint-render
TESTS += test-render test-extremes-render
# Both programs run even when the first fails, so one run shows every FAIL line.
test-render: $(BUILD)/tests/test_render $(BUILD)/tests/test_render_units $(BUILD)/tests/test_render_quad \
             $(BUILD)/tests/test_render_single $(BUILD)/tests/test_render_stats
	@rc=0; for t in $^; do $$t || rc=1; done; exit $$rc
test-extremes-render: $(BUILD)/tests/test_extremes_render
	@$<
HELP_LINES += "make test-render                ray caster: decomposition exact, interpolation, threads, quantization, quads = one ray, precision single, counters"
HELP_LINES += "make test-extremes-render      ray caster at the extremes: opacity 1, alpha 1e-7 x 10^5, steps 1/64..8, corners"

# The benchmark: 256^3 synthetic volumes and the CT head into 512x512 (docs/renderer.md).
BENCH_RENDER_ARGS ?=
bench-render: $(BIN)/semiframe-benchrender
	nice $(BIN)/semiframe-benchrender --data data $(BENCH_RENDER_ARGS)
HELP_LINES += "make bench-render               ms/frame and samples/s of the ray caster, 256^3 -> 512x512"

# The shipped scenes rendered by this tree and by an earlier commit, interleaved
# (docs/renderer.md, "Before and after"). 0653d63: the last commit before the
# quad and eight-lane marches.
RENDER_HISTORY_REV ?= 0653d63
.PHONY: bench-render-history
bench-render-history: | deps-c
	@SHARED_DATA=$(SHARED_DATA) bench/render_history.sh $(RENDER_HISTORY_REV)
HELP_LINES += "make bench-render-history       the scenes' render time now and at RENDER_HISTORY_REV, interleaved (minutes)"

# Lint: the ray caster's sources also pass -Wpedantic -Wconversion (syntax only, fast).
LINT_TARGETS += lint-render
lint-render: | deps-c
	@for f in $(wildcard renderer/*.c) app/benchrender.c; do \
	  $(CC) $(CSTD) $(WARN) $(ALL_INC) $(PKG_CFLAGS) -Wpedantic -Wconversion -Wno-sign-conversion -fsyntax-only $$f || exit 1; done
	@echo "lint-render: renderer/ and app/benchrender.c clean (-Wall -Wextra -Wpedantic -Wconversion)"

# The ray loop and the block copy are the renderer's hot code: -O3 (later flags win)
# buys ~10 % per frame there (docs/renderer.md, "Performance"). Same results: no
# -ffast-math, IEEE double throughout.
$(addprefix $(BUILD)/obj/renderer/,raycast.o raycast_single.o block.o render_blocks.o camera.o tf.o): OPT += -O3
# sqrt() inline (no errno to set: the results are the same; errno is never read); no SLP
# vectorizer there: the four-ray lanes are written with explicit vectors.
$(BUILD)/obj/renderer/raycast.o: OPT += -fno-math-errno -fno-tree-slp-vectorize
$(BUILD)/obj/renderer/raycast_single.o: OPT += -fno-math-errno
