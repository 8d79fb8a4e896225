# mk/fuzz.mk — libFuzzer on every parser (tests/fuzz/, docs/reliability.md).
# Each tests/fuzz/fuzz_<name>.c is one libFuzzer target build/fuzz/fuzz_<name>.
# The layers' sources are rebuilt with clang and coverage instrumentation (gcc's
# libraries have none, so the fuzzer would be blind inside the parsers); ASan+UBSan as
# in the tests.
FUZZ_CC      := clang
FUZZ_CXX     := clang++
FUZZ_SAN     := -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer
# Other parts' sources are compiled without -Werror here: clang warns about things
# gcc does not, and a clang-only warning in someone else's file must not hide a crash.
FUZZ_CFLAGS  := $(CSTD) -Wall -Wextra -O1 -g $(ALL_INC) $(PKG_CFLAGS) -pthread $(FUZZ_SAN)
FUZZ_SRCS    := $(wildcard tests/fuzz/fuzz_*.c)
FUZZ_NAMES   := $(patsubst tests/fuzz/fuzz_%.c,%,$(FUZZ_SRCS))
FUZZ_BINS    := $(FUZZ_NAMES:%=$(BUILD)/fuzz/fuzz_%)
# Each target links only the layer of the parser it drives and the layers below it, so
# that a half-finished file elsewhere cannot stop the fuzzers.
FUZZ_LAYER_stream  := cmodel
FUZZ_LAYER_nrrd    := volume
FUZZ_LAYER_mhd     := volume
FUZZ_LAYER_vtk     := volume
FUZZ_LAYER_raw     := volume
FUZZ_LAYER_nifti   := volume
FUZZ_LAYER_dicom   := volume
FUZZ_LAYER_scene   := scene
FUZZ_LAYER_vectors := vectors
FUZZ_LAYER_stil    := vectors
fuzz_layer_srcs = $(foreach l,$(FUZZ_LAYER_$(1)) $(LAYER_DEPS_$(FUZZ_LAYER_$(1))),$(call layer_srcs,$(l)))
fuzz_objs = $(call src_objs,$(BUILD)/fuzz/obj,$(call fuzz_layer_srcs,$(1)))
# make test: seconds per target; make fuzz: seconds per target (capped at FUZZ_RUNS execs).
FUZZ_SMOKE_SECS ?= 2
FUZZ_SECS    ?= 600
FUZZ_RUNS    ?= 10000000

.PHONY: deps-fuzz fuzz-build fuzz fuzz-seeds test-fuzz-smoke
deps-fuzz:
	@scripts/deps.sh fuzz

$(BUILD)/fuzz/obj/%.o: %.c | deps-fuzz
	@mkdir -p $(dir $@)
	$(FUZZ_CC) $(FUZZ_CFLAGS) $(DEPFLAGS) -fsanitize=fuzzer-no-link -c $< -o $@
# The GDCM shim: clang++, the same sanitizers except vptr and function (their runtime is C++-only and
# the targets link with the C driver). GDCM itself is Debian's build: not instrumented.
$(BUILD)/fuzz/obj/%.o: %.cpp | deps-fuzz
	@mkdir -p $(dir $@)
	$(FUZZ_CXX) -std=c++14 -Wall -Wextra -O1 -g $(ALL_INC) $(GDCM_CFLAGS) -pthread $(FUZZ_SAN) -fno-sanitize=vptr,function \
	  $(DEPFLAGS) -fsanitize=fuzzer-no-link -c $< -o $@
-include $(shell find $(BUILD)/fuzz/obj -name '*.d' 2>/dev/null)
.SECONDEXPANSION:
$(BUILD)/fuzz/fuzz_%: tests/fuzz/fuzz_%.c $$(call fuzz_objs,$$*) $(wildcard tests/fuzz/*.h) | deps-fuzz
	@mkdir -p $(dir $@)
	$(FUZZ_CC) $(FUZZ_CFLAGS) -Werror -fsanitize=fuzzer -Itests/fuzz -o $@ $< $(call fuzz_objs,$*) $(LDLIBS)
# The canary: the stream target with a planted out-of-bounds read, to show that the
# smoke run does catch a bug (the fuzzer must find it within seconds).
$(BUILD)/fuzz/canary_stream: tests/fuzz/fuzz_stream.c $(call fuzz_objs,stream) $(wildcard tests/fuzz/*.h) | deps-fuzz
	@mkdir -p $(dir $@)
	$(FUZZ_CC) $(FUZZ_CFLAGS) -Werror -DFUZZ_CANARY -fsanitize=fuzzer -Itests/fuzz -o $@ $< $(call fuzz_objs,stream) $(LDLIBS)

fuzz-build: $(FUZZ_BINS)

# Seed corpus of the stream target, regenerated from the encoder (committed).
$(BUILD)/fuzz/gen_seeds: tests/fuzz/gen_seeds.c $(call libs_of,cmodel)
	@mkdir -p $(dir $@)
	$(CC) $(CSTD) $(WARN) -O2 $(ALL_INC) -o $@ $^ $(LDLIBS)
fuzz-seeds: $(BUILD)/fuzz/gen_seeds $(BIN)/semiframe-volume_info
	$< tests/fuzz/corpus
	tests/fuzz/gen_seeds_volumes.sh $(BIN)/semiframe-volume_info tests/fuzz/corpus
	mkdir -p tests/fuzz/corpus/scene && cp scenes/*.ini tests/fuzz/corpus/scene/

test-fuzz-smoke: $(FUZZ_BINS) $(BUILD)/fuzz/canary_stream
	@tests/fuzz/run_fuzz.sh smoke $(FUZZ_SMOKE_SECS) $(FUZZ_NAMES)
	@tests/fuzz/run_fuzz.sh canary 30 stream

# Minutes per target; figures appended to build/fuzz/report.txt (docs/reliability.md).
# FUZZ_TARGETS picks a subset, e.g. make fuzz FUZZ_TARGETS="nrrd mhd".
FUZZ_TARGETS ?= $(FUZZ_NAMES)
fuzz: $(FUZZ_TARGETS:%=$(BUILD)/fuzz/fuzz_%)
	@FUZZ_RUNS=$(FUZZ_RUNS) tests/fuzz/run_fuzz.sh long $(FUZZ_SECS) $(FUZZ_TARGETS)

TESTS += test-fuzz-smoke
HELP_LINES += "make fuzz                      every parser under libFuzzer, FUZZ_SECS each (FUZZ_RUNS=1e7 cap)"
HELP_LINES += "make test-fuzz-smoke           a few seconds of each fuzz target plus corpus/regression replay"

