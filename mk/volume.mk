# mk/volume.mk — the volume layer (volume/: readers, writer, synthetic volumes;
# docs/volumes.md): its tests, lint and reader benchmark.

VOLUME_TESTS := test_volume test_volume_nd test_volume_synth
$(foreach t,$(VOLUME_TESTS),$(eval $(call C_TEST,$(t),volume)))

.PHONY: test-volume lint-volume bench-volume
# Budget: < 60 s. The real volumes are data/*.nrrd (with SHARED_DATA holding the
# originals, test_volume also checks that data/ rebuilds them byte for byte).
TESTS += test-volume
test-volume: $(VOLUME_TESTS:%=$(BUILD)/tests/%) $(BIN)/semiframe-volume_info-san
	@rc=0; for t in $(VOLUME_TESTS); do SHARED_DATA=$(SHARED_DATA) $(BUILD)/tests/$$t || rc=1; done; \
	tests/test_volume_cli.sh $(BIN)/semiframe-volume_info-san data || rc=1; exit $$rc
HELP_LINES += "make test-volume              volume readers, synthetic volumes: real files, generated files, every bad input"

# gcc builds them with -Werror for the library; clang (when present) gets a second look.
LINT_TARGETS += lint-volume
lint-volume: | deps-c
	@if command -v clang >/dev/null; then \
	  for f in $(wildcard volume/*.c) $(wildcard tests/test_volume*.c); do \
	    clang $(CSTD) $(WARN) $(ALL_INC) -Itests $(PKG_CFLAGS) -fsyntax-only $$f || exit 1; done; \
	  for f in $(wildcard volume/*.cpp); do \
	    clang++ -std=c++14 $(CXXWARN) $(ALL_INC) $(GDCM_CFLAGS) -fsyntax-only $$f || exit 1; done; \
	  echo "lint-volume: gcc and clang -Wall -Wextra -Werror clean (C and the C++ shim)"; \
	else echo "lint-volume: gcc -Wall -Wextra -Werror clean (clang not installed)"; fi

# Reader throughput on a 256^3 float32 Marschner-Lobb volume (not a test): generate,
# write raw and gzip NRRD, load each, read a 128^3 box of the raw one. Figures: docs/volumes.md.
BENCH_VOL_DIR := $(BUILD)/bench-volume
bench-volume: $(BIN)/semiframe-volume_info
	@mkdir -p $(BENCH_VOL_DIR); b=$(BIN)/semiframe-volume_info; d=$(BENCH_VOL_DIR); \
	TIMEFORMAT='%3R s'; \
	echo "generate 256^3 + write raw NRRD (64 MiB of float32):"; { time nice $$b --synth ml --size 256x256x256 --write-nrrd $$d/ml.nrrd >/dev/null; } 2>&1; \
	echo "generate + write gzip NRRD:"; { time nice $$b --synth ml --size 256x256x256 --write-nrrd $$d/mlz.nrrd --gzip >/dev/null; } 2>&1; \
	ls -l $$d/ml.nrrd $$d/mlz.nrrd | awk '{print "  " $$5 " bytes  " $$9}'; \
	echo "generate only:"; { time nice $$b --synth ml --size 256x256x256 >/dev/null; } 2>&1; \
	echo "load raw NRRD:"; { time nice $$b $$d/ml.nrrd >/dev/null; } 2>&1; \
	echo "load gzip NRRD:"; { time nice $$b $$d/mlz.nrrd >/dev/null; } 2>&1; \
	echo "box 128^3 of the raw NRRD:"; { time nice $$b --box 64,64,64,192,192,192 $$d/ml.nrrd | grep box; } 2>&1; \
	rm -rf $$d
HELP_LINES += "make bench-volume             reader throughput: 256^3 float NRRD raw/gzip load, 128^3 box read"

# teem's NRRD reader against this one (not a test: the evidence for docs/volumes.md, "teem").
.PHONY: eval-teem
eval-teem: $(BIN)/semiframe-volume_info-san | deps-fuzz
	@scripts/deps.sh teem
	@tests/teem/eval_teem.sh $(or $(TEEM_FUZZ_SECS),60)
HELP_LINES += "make eval-teem               teem's NRRD reader on features, bad inputs and a fuzz smoke (report on stdout)"
