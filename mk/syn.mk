# mk/syn.mk — FPGA synthesis, place and route and timing of the chip (syn/, docs/synth.md).
#
# Every run of syn/sf_synth.sh writes one key=value result file under build/synth/; the
# file name says the configuration: <kind>-W<w>-R<round>[-<PARAM>+<value>...].txt with
# kind = generic | latency | hx8k | up5k. syn/synth_report.sh turns them into docs/synth.md.
# `make -j2 synth` runs the independent configurations two at a time.

SYN_OUT    := $(BUILD)/synth
SYN_RTL    := $(CHIP_RTL)
SYN_DEPS   := $(SYN_RTL) syn/sf_synth.sh
SYN_WS     := 8 12 16 24
SYN_ROUNDS := 0 1
# Pipelining before/after: sf_mul's adder-tree levels per register stage at W=16
# (4 = the whole 16x16 product in one stage, 2 = two adders per stage); the third point,
# 1 = one adder per stage, is the chip's default and so is the plain W16-R1 run.
SYN_MUL_LEVELS := 4 2

# Configuration name pieces: W16-R1-MUL_LEVELS+2 -> 16, 1, MUL_LEVELS=2
syn_w = $(patsubst W%,%,$(word 1,$(subst -, ,$(1))))
syn_r = $(patsubst R%,%,$(word 2,$(subst -, ,$(1))))
syn_p = $(subst +,=,$(wordlist 3,99,$(subst -, ,$(1))))

SYN_ALL_WR := $(foreach w,$(SYN_WS),$(foreach r,$(SYN_ROUNDS),W$(w)-R$(r)))
SYN_PIPE   := $(foreach l,$(SYN_MUL_LEVELS),W16-R1-MUL_LEVELS+$(l))
SYN_GENERIC := $(SYN_ALL_WR:%=$(SYN_OUT)/generic-%.txt) $(SYN_PIPE:%=$(SYN_OUT)/generic-%.txt)
SYN_LATENCY := $(SYN_ALL_WR:%=$(SYN_OUT)/latency-%.txt) $(SYN_PIPE:%=$(SYN_OUT)/latency-%.txt)
# Place and route, in priority order (make -j2 starts them in this order): the W=16 headline
# builds and the pipelining points first, then the other roundings and widths. UP5K builds use
# its SB_MAC16 multipliers (sf_comp MUL_DSP=1), plus the LUT-only build at W=16 for comparison
# and for the pipelining points.
SYN_PNR_CFG := hx8k-W16-R1 hx8k-W16-R1-MUL_LEVELS+4 up5k-W16-R1-MUL_DSP+1 hx8k-W16-R0 \
               up5k-W16-R0-MUL_DSP+1 up5k-W16-R1 hx8k-W16-R1-MUL_LEVELS+2 up5k-W16-R1-MUL_LEVELS+4 \
               up5k-W16-R1-MUL_LEVELS+2 \
               hx8k-W8-R1 up5k-W8-R1-MUL_DSP+1 hx8k-W12-R1 up5k-W12-R1-MUL_DSP+1 \
               up5k-W24-R1-MUL_DSP+1 hx8k-W24-R1
SYN_PNR     := $(SYN_PNR_CFG:%=$(SYN_OUT)/%.txt)
SYN_RESULTS := $(SYN_GENERIC) $(SYN_LATENCY) $(SYN_PNR)
# nextpnr seeds (placement is random; the best is kept, the spread reported). One by default
# so that `make synth` stays within half an hour on a shared 2-core machine; e.g.
# `make synth SYN_SEEDS="1 2 3"` for a fuller picture.
SYN_SEEDS ?= 1
# The headline HX8K build and its before-pipelining twin get two seeds each, so that the
# before/after comparison is less at the mercy of one placement.
$(SYN_OUT)/hx8k-W16-R1.txt $(SYN_OUT)/hx8k-W16-R1-MUL_LEVELS+4.txt: SYN_SEEDS = 1 2
# W=24 fills 98% of the HX8K; routing it can take very long on a loaded machine.
$(SYN_OUT)/hx8k-W24-R1.txt: export SF_PNR_TIMEOUT = 900

.PHONY: synth deps-synth test-synth
deps-synth:
	@scripts/deps.sh synth

$(SYN_OUT)/generic-%.txt: $(SYN_DEPS) | deps-synth
	@mkdir -p $(dir $@)
	syn/sf_synth.sh generic $(call syn_w,$*) $(call syn_r,$*) $@ $(call syn_p,$*)
$(SYN_OUT)/latency-%.txt: $(SYN_DEPS) syn/sf_latency_tb.v | deps-hdl
	@mkdir -p $(dir $@)
	syn/sf_synth.sh latency $(call syn_w,$*) $(call syn_r,$*) $@ $(call syn_p,$*)
$(SYN_OUT)/hx8k-%.txt: $(SYN_DEPS) syn/sf_ice40_top.v syn/hx8k_ct256.pcf | deps-synth
	@mkdir -p $(dir $@)
	SF_SEEDS="$(SYN_SEEDS)" syn/sf_synth.sh ice40 hx8k $(call syn_w,$*) $(call syn_r,$*) $@ $(call syn_p,$*)
$(SYN_OUT)/up5k-%.txt: $(SYN_DEPS) syn/sf_ice40_top.v syn/up5k_sg48.pcf | deps-synth
	@mkdir -p $(dir $@)
	SF_SEEDS="$(SYN_SEEDS)" syn/sf_synth.sh ice40 up5k $(call syn_w,$*) $(call syn_r,$*) $@ $(call syn_p,$*)

# The report pastes in the latest formal summary (`make formal`, else `make test-formal`).
docs/synth.md: $(SYN_RESULTS) syn/synth_report.sh
	syn/synth_report.sh $@ $(SYN_RESULTS)

synth: docs/synth.md

# Fast check for `make test`: generic synthesis of W=8 and W=16 has no latch, and the
# latch check itself fires on a module that has one.
test-synth: | deps-synth
	@syn/test_synth.sh

# Lint of the synthesis and proof wrappers (the chip itself is linted by lint-rtl).
SYN_LINT_TOPS := syn/sf_ice40_top.v formal/sf_mul_props.v formal/sf_comp_props.v \
                 formal/sf_comp_stream.v formal/sf_over_lane_props.v
.PHONY: lint-synth
lint-synth: | deps-hdl
	@set -e; for f in $(SYN_LINT_TOPS); do \
	  $(VERILATOR) --lint-only -Wall -Irtl $(SYN_RTL) $$f --top-module $$(basename $$f .v); \
	  $(IVERILOG) -o /dev/null -Irtl $(SYN_RTL) $$f -s $$(basename $$f .v); done
	@$(VERILATOR) --lint-only -Wall --timing -Irtl $(SYN_RTL) syn/sf_latency_tb.v --top-module sf_latency_tb
	@$(IVERILOG) -o /dev/null -Irtl $(SYN_RTL) syn/sf_latency_tb.v -s sf_latency_tb
	@$(VERILATOR) --lint-only -Wall formal/mut/sf_mul_bad_round.v --top-module sf_mul
	@$(IVERILOG) -o /dev/null formal/mut/sf_mul_bad_round.v
	@echo "lint-synth: clean"

LINT_TARGETS += lint-synth
TESTS += test-synth
HELP_LINES += "make -j2 synth               Yosys + nextpnr-ice40 for every W/ROUND and pipelining point -> docs/synth.md (~15 min idle)"
