# mk/tb.mk — the benches (tb/): the chip's Verilator bench and its Icarus vector replay,
# the tree harness and its tests, the protocol monitors' bench, the mid-frame reset bench,
# the soak and the valgrind run (docs/chip.md, docs/tree.md, docs/reliability.md).
#
# Bench C is compiled like a layer (mk/layers.mk: tb may use util, cmodel, vectors) and
# linked with those layers' libraries; the Verilator layer is thin C++ over it.

TB_LIBS := $(call libs_of,tb)
# The benches' C: optimised, not sanitized (they run millions of cycles; the C models
# they call are also covered by the sanitized tests).
$(BUILD)/obj/tb/%.o: OPT := -O2 -g

# ---- the chip bench (Verilator) -------------------------------------------------
#   make test-chip      every instance of tb/chip_top.v (W 8/12/16/24 x ROUND 0/1 +
#                       pipeline variants, each sf_comp_checked) against the C models
#   make bench-chip     Verilator throughput (beats/s, median of 5) and latency
CHIP_BUILD := $(BUILD)/chip
# Verilator models: the C++ layer at -O1 keeps each build short (budget: make test-chip
# under 3 minutes on 2 cores including the build); the benchmark build is -O2.
CHIP_VMAKE_TEST  := OPT_FAST=-O1 OPT_SLOW=-O0 OPT_GLOBAL=-O1
CHIP_VMAKE_BENCH := OPT_FAST=-O2 OPT_SLOW=-O1 OPT_GLOBAL=-O2

# $(1) = build dir, $(2) = extra verilator args, $(3) = make flags for the C++ build
# (The binary is removed first: Verilator's own make does not see chip_tb.o and the
# archives as prerequisites and would not relink.)
define CHIP_VERILATE
	@mkdir -p $(1) && rm -f $(1)/Vchip_top
	$(VERILATOR) $(VFLAGS) --cc --exe --build -j 2 --x-assign unique --x-initial unique \
	  --top-module chip_top --Mdir $(1) -o Vchip_top $(2) \
	  -CFLAGS "$(VERILATOR_CFLAGS) -I$(CURDIR)/tb" -MAKEFLAGS "$(3)" \
	  tb/chip_top.v $(CURDIR)/tb/chip_main.cpp $(CURDIR)/$(BUILD)/obj/tb/chip_tb.o $(TB_LIBS:%=$(CURDIR)/%) \
	  >$(1)/build.log 2>&1 || { tail -n 30 $(1)/build.log; exit 1; }
endef

$(CHIP_BUILD)/test/Vchip_top: tb/chip_top.v tb/chip_main.cpp tb/chip_tb.h $(CHIP_RTL) $(CHECK_RTL) $(BUILD)/obj/tb/chip_tb.o $(TB_LIBS) | deps-hdl
	$(call CHIP_VERILATE,$(CHIP_BUILD)/test,,$(CHIP_VMAKE_TEST))
$(CHIP_BUILD)/bench/Vchip_top: tb/chip_top.v tb/chip_main.cpp tb/chip_tb.h $(CHIP_RTL) $(BUILD)/obj/tb/chip_tb.o $(TB_LIBS) | deps-hdl
	$(call CHIP_VERILATE,$(CHIP_BUILD)/bench,-GNINST=1 -GFIRST=5 -DCHIP_TOP_PLAIN,$(CHIP_VMAKE_BENCH))

.PHONY: test-chip bench-chip chip-tb
chip-tb: $(CHIP_BUILD)/test/Vchip_top
TESTS += test-chip
test-chip: $(CHIP_BUILD)/test/Vchip_top
	@$< +verilator+seed+7 +verilator+rand+reset+2 $(CHIP_ARGS)
bench-chip: $(CHIP_BUILD)/bench/Vchip_top
	@nice $< --bench $(CHIP_ARGS)
HELP_LINES += "make test-chip          chip RTL vs C model: every W/ROUND, random stalls, extremes, resets"
HELP_LINES += "make bench-chip         Verilator throughput (beats/s) and latency of one chip"

# ---- the chip's vectors under Icarus ----------------------------------------------
# Vectors from the cycle-accurate C model (tb/icarus/chip_vecgen.c, format in
# docs/vectors.md: meta.txt lists the fields), checked by semiframe vec, replayed
# four-state by tb/icarus/replay_tb.v (which checks meta.txt against itself).
CHIP_VECGEN := $(CHIP_BUILD)/chip_vecgen
$(CHIP_VECGEN): $(BUILD)/obj/tb/icarus/chip_vecgen.o $(BUILD)/obj/tb/icarus/chip_vec.o $(TB_LIBS)
	@mkdir -p $(dir $@)
	$(CC) -o $@ $^ -lm
.PHONY: test-chip-icarus
TESTS += test-chip-icarus
test-chip-icarus: $(CHIP_VECGEN) $(BIN)/semiframe-vec | deps-hdl
	@tb/icarus/chip_icarus.sh $(CHIP_VECGEN) $(CHIP_BUILD)/icarus $(BIN)/semiframe-vec
HELP_LINES += "make test-chip-icarus   Icarus four-state replay of C-model vectors, every W/ROUND, TAG_W/PASS_W variants + canaries"

# ---- the tree harness -------------------------------------------------------------
#   make test-tree-tools   treegen and stream on every topology, their errors
#   make test-tree-sim     the RTL tree against the C model (Verilator), every topology and view
#   make bench-tree        tree simulation speed, 8 and 64 leaves at 1024x1024
# tb/tree_build.sh links the harness archive build/tree/libtree-OPT.a: the harness
# logic (tb/tree_tb.c) and the layers it uses; "test" at -O2, "fast" (the benchmark's)
# at -O3 -march=native.
TREE_DIR := $(BUILD)/tree
TREE_LAYER_SRCS := $(foreach l,$(LAYER_DEPS_tb),$(call layer_srcs,$(l)))
$(TREE_DIR)/obj-fast/%.o: %.c | deps-c
	@mkdir -p $(dir $@)
	$(CC) $(CSTD) $(WARN) -O3 -march=native $(call layer_inc,tb) $(DEPFLAGS) -c $< -o $@
$(TREE_DIR)/libtree-test.a: $(TREE_LAYER_SRCS:%.c=$(BUILD)/obj/%.o) $(BUILD)/obj/tb/tree_tb.o
	@mkdir -p $(dir $@)
	rm -f $@ && ar rcs $@ $^
$(TREE_DIR)/libtree-fast.a: $(TREE_LAYER_SRCS:%.c=$(TREE_DIR)/obj-fast/%.o) $(TREE_DIR)/obj-fast/tb/tree_tb.o
	@mkdir -p $(dir $@)
	rm -f $@ && ar rcs $@ $^
-include $(shell find $(TREE_DIR)/obj-fast -name '*.d' 2>/dev/null)

.PHONY: tree-tools test-tree-tools test-tree-sim lint-tree bench-tree
tree-tools: $(BIN)/semiframe-treegen $(BIN)/semiframe-stream $(BIN)/semiframe-treegen-san \
            $(BIN)/semiframe-stream-san $(TREE_DIR)/libtree-test.a $(TREE_DIR)/libtree-fast.a
TESTS += test-tree-tools test-tree-sim
test-tree-tools: tree-tools
	@BIN=$(BIN) tests/test_tree_tools.sh
test-tree-sim: tree-tools | deps-hdl
	@BIN=$(BIN) TREE_NO_MAKE=1 nice tests/test_tree_sim.sh
# The same with the three other large trees (3x3x3, 2x3x5 at W=8, 8x4x2): minutes more.
.PHONY: test-tree-sim-full
test-tree-sim-full: tree-tools | deps-hdl
	@BIN=$(BIN) TREE_NO_MAKE=1 SF_TREE_SIM_FULL=1 nice tests/test_tree_sim.sh
LINT_TARGETS += lint-tree
lint-tree: tree-tools | deps-hdl
	@BIN=$(BIN) TREE_NO_MAKE=1 tests/test_tree_lint.sh
bench-tree: tree-tools | deps-hdl
	@BIN=$(BIN) TREE_NO_MAKE=1 tb/tree_bench.sh
HELP_LINES += "make test-tree-sim      the RTL tree against the C model (Verilator), every topology and view"
HELP_LINES += "make test-tree-sim-full  the same plus the 3x3x3, 2x3x5 (W=8) and 8x4x2 trees (not in make test)"
HELP_LINES += "make bench-tree         tree simulation speed, 8 and 64 leaves at 1024x1024"
HELP_LINES += "CHIPS=\"rtl minimal comb null\" make bench-tree  the same, the chip against the floor chips of tb/floor"

# ---- protocol monitors ------------------------------------------------------------
# rtl/sf_axis_check.v (one port) and rtl/sf_axis_pair_check.v (EOL count on both
# inputs of a chip), exercised by tb/reliab/axis_check_tb.v in Icarus (four-state)
# and Verilator (--binary --timing), each fault once and correct traffic.
RB        := $(BUILD)/reliab
CHECK_TB  := tb/reliab/axis_check_tb.v $(filter-out rtl/sf_comp_checked.v,$(CHECK_RTL)) tb/reliab/xorshift.vh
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
.PHONY: test-checkers
TESTS += test-checkers
test-checkers: $(RB)/axis_check_tb.vvp $(RB)/axis_check_tb_fatal.vvp $(RB)/vchk/axis_check_tb $(RB)/vchk-fatal/axis_check_tb
	@tb/reliab/run_axis_check.sh $^
HELP_LINES += "make test-checkers      AXI4-Stream monitors fire on each injected fault, silent on good traffic"

# ---- mid-frame reset, four-state (Icarus) --------------------------------------------
# tb/reliab/reset_tb.v: sf_comp_checked under reset in mid frame, W = 8, 16, 24, the
# configuration in the SOF beats' tuser, expected beats from the C model
# (tb/reliab/reset_vec.c); X/Z after reset fails.
$(RB)/reset_vec: $(BUILD)/obj/tb/reliab/reset_vec.o $(TB_LIBS)
	@mkdir -p $(dir $@)
	$(CC) -o $@ $^ -lm
.PHONY: test-reset-fourstate
TESTS += test-reset-fourstate
test-reset-fourstate: $(RB)/reset_vec | deps-hdl
	@tb/reliab/run_reset.sh $(RB)/reset_vec $(CHECK_RTL) $(CHIP_RTL)
HELP_LINES += "make test-reset-fourstate  Icarus: reset mid-frame recovers at the next SOF; X/Z after reset fails"

# ---- soak and valgrind ---------------------------------------------------------------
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
$(BUILD)/soak/soak_tb.o: tb/reliab/soak_tb.c | deps-c
	@mkdir -p $(dir $@)
	$(CC) $(CSTD) $(WARN) -O3 -march=native $(call layer_inc,tb) $(DEPFLAGS) -c $< -o $@
$(BUILD)/soak/libsoak.a: $(BUILD)/soak/soak_tb.o $(TREE_DIR)/libtree-fast.a
	@mkdir -p $(dir $@)
	objcopy --weaken-symbol=tree_tb_main $(TREE_DIR)/obj-fast/tb/tree_tb.o $(BUILD)/soak/tree_tb_weak.o
	rm -f $@ && ar rcs $@ $(BUILD)/soak/soak_tb.o $(BUILD)/soak/tree_tb_weak.o $(TREE_LAYER_SRCS:%.c=$(TREE_DIR)/obj-fast/%.o)
.PHONY: soak test-soak-smoke test-valgrind deps-valgrind
soak: tree-tools $(BUILD)/soak/libsoak.a | deps-hdl
	@BIN=$(BIN) SOAK_PLAIN=$(SOAK_PLAIN) SOAK_CHUNKS=$(SOAK_CHUNKS) SOAK_JOBS=$(SOAK_JOBS) tb/reliab/run_soak.sh long $(SOAK_GRID) $(SOAK_BEATS)
test-soak-smoke: tree-tools $(BUILD)/soak/libsoak.a | deps-hdl
	@BIN=$(BIN) tb/reliab/run_soak.sh smoke 2x2x1 200000

# Verilated harnesses under valgrind (Verilator's runtime is not ASan-built).
$(RB)/valgrind_canary: tests/reliab/valgrind_canary.c
	@mkdir -p $(dir $@)
	$(CC) $(CSTD) -O0 -g -o $@ $<
deps-valgrind:
	@scripts/deps.sh valgrind
test-valgrind: $(RB)/valgrind_canary tree-tools $(BUILD)/soak/libsoak.a | deps-hdl deps-valgrind
	@bin=$$(BIN=$(BIN) TREE_NO_MAKE=1 tb/tree_build.sh --grid 2x2x1 --w 16 --round 1 --quiet) && \
	  soak=$$(BIN=$(BIN) tb/reliab/soak_build.sh --grid 2x2x1 --w 16 --round 1) && \
	  tests/reliab/run_valgrind.sh $(RB)/valgrind_canary $$bin $$soak
TESTS += test-soak-smoke test-valgrind
HELP_LINES += "make soak               10^8 beats through the 64-leaf tree, random stalls, every beat checked"
HELP_LINES += "make test-valgrind      the Verilated tree harness and soak under valgrind memcheck"

# ---- STIL -------------------------------------------------------------------------
.PHONY: test-stil
TESTS += test-stil
test-stil: $(CHIP_VECGEN) $(BIN)/semiframe-vec-san | deps-hdl
	@tests/test_stil.sh $(CHIP_VECGEN) $(BIN)/semiframe-vec-san
HELP_LINES += "make test-stil          vector sets as STIL: round trip, replay of the read-back set, damaged files refused"
