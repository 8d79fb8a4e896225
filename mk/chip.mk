# mk/chip.mk — the compositing chip: Verilator bench, Icarus vector bench, arithmetic
# tests, RTL lint, benchmark (docs/chip.md).
#
#   make test-chip          every chip instance (W 8/12/16/24 x ROUND 0/1 + pipeline
#                           variants, tb/chip_top.v) against the C model, one Verilator build;
#                           every instance sf_comp_checked (protocol monitors on its ports)
#   make test-arith         sf_mul against exact integer division, every pair, W = 8..12
#   make test-arith-long    the same at W = 16 (4.3e9 pairs a rounding mode; minutes)
#   make test-chip-icarus   four-state replay of C-model vectors with iverilog -g2005
#   make lint-rtl           verilator --lint-only -Wall and iverilog -g2005 -Wall on rtl/*.v
#   make bench-chip         Verilator throughput (beats/s, median of 5) and latency

CHIP_BUILD := $(BUILD)/chip
RTL_SRCS   := $(wildcard rtl/*.v)
CHIP_RTL   := rtl/sf_comp.v rtl/sf_mul.v rtl/sf_skid.v
# The test build's chips are sf_comp_checked (docs/reliability.md, "Protocol checkers");
# the benchmark build times plain sf_comp (tb/chip_top.v, CHIP_TOP_PLAIN).
CHIP_CHECKED_RTL := rtl/sf_comp_checked.v rtl/sf_axis_check.v rtl/sf_axis_pair_check.v
# The bench's C logic: optimised, not sanitized (it runs millions of cycles; the C
# model it calls is also covered by the sanitized tests).
CHIP_TB_CFLAGS := $(CSTD) $(WARN) -O2 -g $(INCLUDES) -Itests -Itb

# The chip's benches link only the C they use (the chip model, errors, stream files),
# as their own archive: an edit elsewhere in the library (the renderer, say) neither
# rebuilds the Verilator models nor, if it does not compile, breaks the chip's tests.
CHIP_MODEL_SRCS := cmodel/sf_chip.c cmodel/sf_err.c cmodel/sf_frame.c cmodel/sf_file.c cmodel/sf_randframe.c
CHIP_MODEL_OBJS := $(CHIP_MODEL_SRCS:cmodel/%.c=$(CHIP_BUILD)/obj/%.o)
CHIP_LIB := $(CHIP_BUILD)/libsfchip.a
$(CHIP_BUILD)/obj/%.o: cmodel/%.c cmodel/sf_chip.h cmodel/sf_arith.h cmodel/sf_err.h cmodel/sf_frame.h cmodel/sf_file.h cmodel/sf_randframe.h | deps-c
	@mkdir -p $(dir $@)
	$(CC) $(CSTD) $(WARN) -O2 -g $(INCLUDES) -c $< -o $@
$(CHIP_LIB): $(CHIP_MODEL_OBJS)
	rm -f $@ && ar rcs $@ $^

# Verilator models: the C++ layer at -O1 keeps each build short (budget: make test-chip
# under 3 minutes on 2 cores including the build); the benchmark build is -O2.
CHIP_VMAKE_TEST  := OPT_FAST=-O1 OPT_SLOW=-O0 OPT_GLOBAL=-O1
CHIP_VMAKE_BENCH := OPT_FAST=-O2 OPT_SLOW=-O1 OPT_GLOBAL=-O2

$(CHIP_BUILD)/chip_tb.o: tb/chip_tb.c tb/chip_tb.h cmodel/sf_chip.h cmodel/sf_arith.h cmodel/sf_randframe.h tests/check.h | deps-c
	@mkdir -p $(dir $@)
	$(CC) $(CHIP_TB_CFLAGS) -c $< -o $@

# $(1) = build dir, $(2) = extra verilator args, $(3) = make flags for the C++ build
# (The binary is removed first: Verilator's own make does not see chip_tb.o and
# libsf.a as prerequisites and would not relink.)
define CHIP_VERILATE
	@mkdir -p $(1) && rm -f $(1)/Vchip_top
	$(VERILATOR) $(VFLAGS) --cc --exe --build -j 2 --x-assign unique --x-initial unique \
	  --top-module chip_top --Mdir $(1) -o Vchip_top $(2) \
	  -CFLAGS "$(VERILATOR_CFLAGS) -I$(CURDIR)/tb" -MAKEFLAGS "$(3)" \
	  tb/chip_top.v $(CURDIR)/tb/chip_main.cpp $(CURDIR)/$(CHIP_BUILD)/chip_tb.o $(CURDIR)/$(CHIP_LIB) \
	  >$(1)/build.log 2>&1 || { tail -n 30 $(1)/build.log; exit 1; }
endef

$(CHIP_BUILD)/test/Vchip_top: tb/chip_top.v tb/chip_main.cpp tb/chip_tb.h $(CHIP_RTL) $(CHIP_CHECKED_RTL) $(CHIP_BUILD)/chip_tb.o $(CHIP_LIB) | deps-hdl
	$(call CHIP_VERILATE,$(CHIP_BUILD)/test,,$(CHIP_VMAKE_TEST))

$(CHIP_BUILD)/bench/Vchip_top: tb/chip_top.v tb/chip_main.cpp tb/chip_tb.h $(CHIP_RTL) $(CHIP_BUILD)/chip_tb.o $(CHIP_LIB) | deps-hdl
	$(call CHIP_VERILATE,$(CHIP_BUILD)/bench,-GNINST=1 -GFIRST=5 -DCHIP_TOP_PLAIN,$(CHIP_VMAKE_BENCH))

.PHONY: test-chip bench-chip lint-rtl chip-tb
chip-tb: $(CHIP_BUILD)/test/Vchip_top

TESTS += test-chip
test-chip: $(CHIP_BUILD)/test/Vchip_top
	@$< +verilator+seed+7 +verilator+rand+reset+2 $(CHIP_ARGS)

bench-chip: $(CHIP_BUILD)/bench/Vchip_top
	@nice $< --bench $(CHIP_ARGS)

# Lint: every rtl/*.v with itself as the top, sf_comp/sf_mul at every W and ROUND,
# and the bench top; then Icarus over all of rtl/ (any warning fails).
LINT_TARGETS += lint-rtl
# The tree benchmark's floor chips (CHIPS=... make bench-tree; not the chip)
FLOOR_SRCS := $(wildcard tb/floor/*/sf_comp.v)
lint-rtl: | deps-hdl
	@set -e; for f in $(RTL_SRCS); do \
	  $(VERILATOR) --lint-only -Wall -Irtl --top-module $$(basename $$f .v) $$f; done; \
	for w in 8 12 16 24; do for r in 0 1; do \
	  $(VERILATOR) --lint-only -Wall -Irtl -GW=$$w -GROUND=$$r rtl/sf_comp.v; \
	  $(VERILATOR) --lint-only -Wall -Irtl -GW=$$w -GROUND=$$r -GMUL_DSP=1 rtl/sf_comp.v; \
	  $(VERILATOR) --lint-only -Wall -Irtl -GW=$$w -GROUND=$$r -GMUL_LEVELS=2 rtl/sf_mul.v; done; done; \
	$(VERILATOR) --lint-only -Wall -Irtl tb/chip_top.v; \
	$(VERILATOR) --lint-only -Wall -Irtl -DCHIP_TOP_PLAIN tb/chip_top.v; \
	for f in $(FLOOR_SRCS); do $(VERILATOR) --lint-only -Wall -Irtl -I$$(dirname $$f) $$f rtl/sf_skid.v --top-module sf_comp; \
	  out=$$($(IVERILOG) -o /dev/null -I$$(dirname $$f) -s sf_comp $$f rtl/sf_skid.v 2>&1); \
	  if [ -n "$$out" ]; then echo "$$out"; echo "lint-rtl: iverilog warnings ($$f)"; exit 1; fi; done; \
	out=$$($(IVERILOG) -o /dev/null $(RTL_SRCS) 2>&1); \
	if [ -n "$$out" ]; then echo "$$out"; echo "lint-rtl: iverilog warnings"; exit 1; fi; \
	echo "lint-rtl: verilator -Wall and iverilog -g2005 -Wall clean on $(words $(RTL_SRCS)) files and the $(words $(FLOOR_SRCS)) benchmark floor chips"

HELP_LINES += "make test-chip          chip RTL vs C model: every W/ROUND, random stalls, extremes, resets"
HELP_LINES += "make bench-chip         Verilator throughput (beats/s) and latency of one chip"
HELP_LINES += "make lint-rtl           verilator -Wall + iverilog -g2005 -Wall on rtl/*.v"

# Arithmetic: every pair at W = 8..12 under the sanitizers (the pattern rule of
# mk/common.mk); W = 16 is 8.6e9 multiplies, so that run uses an -O2 build without
# sanitizers and sits behind its own target.
TESTS += test-arith
.PHONY: test-arith test-arith-long
test-arith: $(BUILD)/tests/test_arith
	@$<

$(CHIP_BUILD)/test_arith_fast: tests/test_arith.c cmodel/sf_arith.h tests/check.h | deps-c
	@mkdir -p $(dir $@)
	$(CC) $(CSTD) $(WARN) -O2 $(INCLUDES) -Itests -o $@ $<

test-arith-long: $(CHIP_BUILD)/test_arith_fast
	@nice $< --w 16

HELP_LINES += "make test-arith         sf_mul vs exact division, every pair W=8..12"
HELP_LINES += "make test-arith-long    the same at W=16 (4.3e9 pairs a rounding mode)"

# Icarus: vectors from the cycle-accurate C model (tb/icarus/chip_vecgen.c, format in
# docs/vectors.md), replayed four-state by tb/icarus/chip_replay_tb.v.
CHIP_VECGEN := $(CHIP_BUILD)/chip_vecgen
$(CHIP_VECGEN): tb/icarus/chip_vecgen.c tb/icarus/chip_vec.c tb/icarus/chip_vec.h $(CHIP_LIB) | deps-c
	@mkdir -p $(dir $@)
	$(CC) $(CHIP_TB_CFLAGS) -Itb/icarus -o $@ tb/icarus/chip_vecgen.c tb/icarus/chip_vec.c $(CHIP_LIB) -lm

TESTS += test-chip-icarus
.PHONY: test-chip-icarus chip-vectors
test-chip-icarus: $(CHIP_VECGEN) $(BIN)/semiframe-vec | deps-hdl
	@tb/icarus/chip_icarus.sh $(CHIP_VECGEN) $(CHIP_BUILD)/icarus $(BIN)/semiframe-vec

HELP_LINES += "make test-chip-icarus   Icarus four-state replay of C-model vectors, every W/ROUND + canaries"

# The two C models of the chip against each other, sanitized (own rule: only the chip's
# sources, so the test does not depend on the rest of the library compiling).
TESTS += test-chip-model
.PHONY: test-chip-model
$(BUILD)/chip/test_chip_model: tests/test_chip_model.c $(CHIP_MODEL_SRCS) cmodel/sf_chip.h cmodel/sf_arith.h tests/check.h | deps-c
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS_SAN) -Itests -o $@ tests/test_chip_model.c $(CHIP_MODEL_SRCS) -lm
test-chip-model: $(BUILD)/chip/test_chip_model
	@$<
