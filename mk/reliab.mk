# reliab.mk — reliability: libFuzzer targets for every parser, AXI4-Stream protocol
# checkers, the soak run, four-state and reset checks (issue 9, docs/reliability.md).

# ---- Fuzzing ------------------------------------------------------------------
# Each tests/fuzz/fuzz_<name>.c is one libFuzzer target build/fuzz/fuzz_<name>.
# The library is rebuilt with clang and coverage instrumentation (gcc's libsf.a has
# none, so the fuzzer would be blind inside the parsers); ASan+UBSan as in the tests.
FUZZ_CC      := clang
FUZZ_SAN     := -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer
# Other parts' sources are compiled without -Werror here: clang warns about things
# gcc does not, and a clang-only warning in someone else's file must not hide a crash.
FUZZ_CFLAGS  := $(CSTD) -Wall -Wextra -O1 -g $(INCLUDES) $(PKG_CFLAGS) -pthread $(FUZZ_SAN)
FUZZ_SRCS    := $(wildcard tests/fuzz/fuzz_*.c)
FUZZ_NAMES   := $(patsubst tests/fuzz/fuzz_%.c,%,$(FUZZ_SRCS))
FUZZ_BINS    := $(FUZZ_NAMES:%=$(BUILD)/fuzz/fuzz_%)
# Each target links only the sources of the parser it drives (not all of libsf), so
# that a half-finished file elsewhere in the library cannot stop the fuzzers.
FUZZ_VOLUME_SRCS := $(filter-out %_main.c,$(wildcard renderer/volume_*.c)) cmodel/sf_err.c
FUZZ_DEPS_stream := cmodel/sf_frame.c cmodel/sf_file.c cmodel/sf_err.c
FUZZ_DEPS_nrrd   := $(FUZZ_VOLUME_SRCS)
FUZZ_DEPS_mhd    := $(FUZZ_VOLUME_SRCS)
FUZZ_DEPS_vtk    := $(FUZZ_VOLUME_SRCS)
FUZZ_DEPS_raw    := $(FUZZ_VOLUME_SRCS)
FUZZ_DEPS_scene  := renderer/sf_scene.c cmodel/sf_kd.c cmodel/sf_err.c
FUZZ_DEPS_vectors := cmodel/sf_vec.c cmodel/sf_file.c cmodel/sf_err.c
fuzz_objs = $(patsubst %.c,$(BUILD)/fuzz/obj/%.o,$(FUZZ_DEPS_$(1)))
# make test: seconds per target; make fuzz: seconds per target (capped at FUZZ_RUNS execs).
FUZZ_SMOKE_SECS ?= 4
FUZZ_SECS    ?= 600
FUZZ_RUNS    ?= 10000000

.PHONY: deps-fuzz fuzz-build fuzz fuzz-seeds test-fuzz-smoke
deps-fuzz:
	@scripts/deps.sh fuzz

$(BUILD)/fuzz/obj/%.o: %.c $(HDRS) | deps-fuzz
	@mkdir -p $(dir $@)
	$(FUZZ_CC) $(FUZZ_CFLAGS) -fsanitize=fuzzer-no-link -c $< -o $@
.SECONDEXPANSION:
$(BUILD)/fuzz/fuzz_%: tests/fuzz/fuzz_%.c $$(call fuzz_objs,$$*) $(wildcard tests/fuzz/*.h) $(HDRS) | deps-fuzz
	@mkdir -p $(dir $@)
	$(FUZZ_CC) $(FUZZ_CFLAGS) -Werror -fsanitize=fuzzer -Itests/fuzz -o $@ $< $(call fuzz_objs,$*) $(LDLIBS)
# The canary: the stream target with a planted out-of-bounds read, to show that the
# smoke run does catch a bug (the fuzzer must find it within seconds).
$(BUILD)/fuzz/canary_stream: tests/fuzz/fuzz_stream.c $(call fuzz_objs,stream) $(wildcard tests/fuzz/*.h) $(HDRS) | deps-fuzz
	@mkdir -p $(dir $@)
	$(FUZZ_CC) $(FUZZ_CFLAGS) -Werror -DFUZZ_CANARY -fsanitize=fuzzer -Itests/fuzz -o $@ $< $(call fuzz_objs,stream) $(LDLIBS)

fuzz-build: $(FUZZ_BINS)

# Seed corpus of the stream target, regenerated from the encoder (committed).
$(BUILD)/fuzz/gen_seeds: tests/fuzz/gen_seeds.c $(LIB) $(HDRS)
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS) -o $@ $< $(LIB) $(LDLIBS)
fuzz-seeds: $(BUILD)/fuzz/gen_seeds
	$< tests/fuzz/corpus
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

# ---- Protocol checkers ----------------------------------------------------------
# rtl/sf_axis_check.v (one port) and rtl/sf_axis_pair_check.v (EOL count on both
# inputs of a chip), exercised by tb/reliab/axis_check_tb.v in Icarus (four-state)
# and Verilator (--binary --timing), each fault once and correct traffic.
CHECK_RTL := rtl/sf_axis_check.v rtl/sf_axis_pair_check.v
RB        := $(BUILD)/reliab
# The bench and what it includes (compiled: the .v files only)
CHECK_TB  := tb/reliab/axis_check_tb.v $(CHECK_RTL) tb/reliab/xorshift.vh

.PHONY: test-checkers lint-reliab
$(RB)/axis_check_tb.vvp: $(CHECK_TB) | deps-hdl
	@mkdir -p $(dir $@)
	$(IVERILOG) -o $@ $(filter %.v,$^)
$(RB)/axis_check_tb_fatal.vvp: $(CHECK_TB) | deps-hdl
	@mkdir -p $(dir $@)
	$(IVERILOG) -DFATAL_MONITORS -o $@ $(filter %.v,$^)
$(RB)/vchk/axis_check_tb: $(CHECK_TB) | deps-hdl
	@mkdir -p $(dir $@)
	$(VERILATOR) --binary --timing -Wall -Mdir $(dir $@) --top-module axis_check_tb -j 2 \
	  -CFLAGS -O1 -o axis_check_tb $(filter %.v,$^) >$(RB)/vchk.log 2>&1 || { cat $(RB)/vchk.log; exit 1; }
$(RB)/vchk-fatal/axis_check_tb: $(CHECK_TB) | deps-hdl
	@mkdir -p $(dir $@)
	$(VERILATOR) --binary --timing -Wall -DFATAL_MONITORS -Mdir $(dir $@) --top-module axis_check_tb -j 2 \
	  -CFLAGS -O1 -o axis_check_tb $(filter %.v,$^) >$(RB)/vchk-fatal.log 2>&1 || { cat $(RB)/vchk-fatal.log; exit 1; }

test-checkers: $(RB)/axis_check_tb.vvp $(RB)/axis_check_tb_fatal.vvp $(RB)/vchk/axis_check_tb $(RB)/vchk-fatal/axis_check_tb
	@tb/reliab/run_axis_check.sh $^

# The monitors lint clean on their own, and vanish under synthesis (0 cells).
lint-reliab: | deps-hdl
	$(VERILATOR) --lint-only -Wall rtl/sf_axis_check.v
	$(VERILATOR) --lint-only -Wall rtl/sf_axis_pair_check.v
	$(VERILATOR) --lint-only -Wall -Irtl rtl/sf_comp_checked.v
	$(VERILATOR) --lint-only -Wall -Irtl -GCHECK_FRAME=0 rtl/sf_comp_checked.v
	$(IVERILOG) -o /dev/null $(CHECK_RTL)

TESTS += test-checkers
LINT_TARGETS += lint-reliab
HELP_LINES += "make test-checkers             AXI4-Stream monitors fire on each injected fault, silent on good traffic"

# ---- Mid-frame reset and four-state (Icarus) --------------------------------------
# tb/reliab/reset_tb.v: sf_comp_checked under reset in mid frame, W = 8, 16, 24,
# expected beats from the C model (tb/reliab/reset_vec.c); X/Z after reset fails.
CHIP_RTL := $(filter-out $(CHECK_RTL) rtl/sf_comp_checked.v,$(wildcard rtl/*.v))
$(RB)/reset_vec: tb/reliab/reset_vec.c $(LIB) $(HDRS)
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS) -o $@ $< $(LIB) $(LDLIBS)

.PHONY: test-reset-fourstate
test-reset-fourstate: $(RB)/reset_vec | deps-hdl
	@tb/reliab/run_reset.sh $(RB)/reset_vec rtl/sf_comp_checked.v $(CHIP_RTL) $(CHECK_RTL)

TESTS += test-reset-fourstate
HELP_LINES += "make test-reset-fourstate      Icarus: reset mid-frame recovers at the next SOF; X/Z after reset fails"

# ---- Bad inputs -----------------------------------------------------------------
# Every bad-input class of docs/reliability.md against the sanitized programs: exit
# 1 or 2, one line on stderr naming the input, no sanitizer report. Writes the
# doc's table to build/reliab/bad_inputs.md.
BAD_PROGS := $(BIN)/semiframe-stream-san $(BIN)/semiframe-volume_info-san $(BIN)/semiframe-render-san \
             $(BIN)/semiframe-vec-san
.PHONY: test-bad-inputs
test-bad-inputs: $(BAD_PROGS)
	@tests/reliab/bad_inputs.sh $(BAD_PROGS)

TESTS += test-bad-inputs
HELP_LINES += "make test-bad-inputs           every bad-input class: non-zero exit, one line naming the input, no crash"

# ---- Soak ------------------------------------------------------------------------
# tb/reliab/soak_tb.c over the tree's Verilator layer, every chip sf_comp_checked.
# make soak: 10^8 root beats through the 64-leaf tree (4x4x4) under random stalls.
# make test runs a 4-leaf smoke of the same machinery plus its two self-checks.
SOAK_GRID  ?= 4x4x4
SOAK_BEATS ?= 1e8
# SOAK_PLAIN=0 (default): every chip sf_comp_checked (monitors on all ports); 1: plain
# sf_comp chips, about 1.5x faster.
SOAK_PLAIN ?= 0
# Split into SOAK_CHUNKS complete runs (seeds 1..), SOAK_JOBS at a time.
SOAK_CHUNKS ?= 4
SOAK_JOBS ?= 1
.PHONY: soak test-soak-smoke test-valgrind
soak: tree-tools deps-hdl
	@SOAK_PLAIN=$(SOAK_PLAIN) SOAK_CHUNKS=$(SOAK_CHUNKS) SOAK_JOBS=$(SOAK_JOBS) tb/reliab/run_soak.sh long $(SOAK_GRID) $(SOAK_BEATS)
test-soak-smoke: tree-tools deps-hdl
	@tb/reliab/run_soak.sh smoke 2x2x1 200000

# Verilated harnesses under valgrind (Verilator's runtime is not ASan-built).
$(RB)/valgrind_canary: tests/reliab/valgrind_canary.c
	@mkdir -p $(dir $@)
	$(CC) $(CSTD) -O0 -g -o $@ $<
# valgrind is in no group of scripts/deps.sh: checked (and installed as root) here.
.PHONY: deps-valgrind
deps-valgrind:
	@command -v valgrind >/dev/null 2>&1 || { \
	  if [ "$$(id -u)" = 0 ]; then echo "reliab.mk: installing valgrind" >&2; \
	    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends valgrind >/dev/null || \
	    { apt-get update -qq >/dev/null && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends valgrind >/dev/null; }; \
	  else echo "reliab.mk: valgrind missing; run: sudo apt-get update && sudo apt-get install -y valgrind" >&2; exit 1; fi; }
test-valgrind: $(RB)/valgrind_canary tree-tools deps-hdl deps-valgrind
	@bin=$$(TREE_NO_MAKE=1 tb/tree_build.sh --grid 2x2x1 --quiet) && \
	  soak=$$(tb/reliab/soak_build.sh --grid 2x2x1) && \
	  tests/reliab/run_valgrind.sh $(RB)/valgrind_canary $$bin $$soak

TESTS += test-soak-smoke test-valgrind
HELP_LINES += "make soak                      10^8 beats through the 64-leaf tree, random stalls, every beat checked"
HELP_LINES += "make test-valgrind             the Verilated tree harness and soak under valgrind memcheck"
