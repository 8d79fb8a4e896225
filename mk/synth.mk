# mk/synth.mk — synthesis, place and route, timing and formal proofs of the chip (issue 7).
#
# Every run of syn/sf_synth.sh writes one key=value result file under build/synth/; the
# file name says the configuration: <kind>-W<w>-R<round>[-<PARAM>+<value>...].txt with
# kind = generic | latency | hx8k | up5k. syn/synth_report.sh turns them into docs/synth.md.
# `make -j2 synth` runs the independent configurations two at a time.

SYN_OUT    := $(BUILD)/synth
SYN_RTL    := $(wildcard rtl/*.v)
SYN_DEPS   := $(SYN_RTL) syn/sf_synth.sh
SYN_WS     := 8 12 16 24
SYN_ROUNDS := 0 1
# Pipelining before/after (issue 7): sf_mul's adder-tree levels per register stage at W=16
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
# Place and route: W=16 both roundings on both devices, the other widths rounded, and the
# pipelining points. UP5K runs use its SB_MAC16 multipliers (sf_comp MUL_DSP=1), plus the
# LUT-only build at W=16 for comparison (and for the pipelining points).
SYN_PNR_HX8K := W16-R0 W16-R1 W8-R1 W12-R1 W24-R1 $(SYN_PIPE)
SYN_PNR_UP5K := $(foreach c,W16-R0 W16-R1 W8-R1 W12-R1 W24-R1,$(c)-MUL_DSP+1) W16-R1 $(SYN_PIPE)
SYN_PNR     := $(SYN_PNR_HX8K:%=$(SYN_OUT)/hx8k-%.txt) $(SYN_PNR_UP5K:%=$(SYN_OUT)/up5k-%.txt)
SYN_RESULTS := $(SYN_GENERIC) $(SYN_LATENCY) $(SYN_PNR)
# nextpnr seeds: several at W=16 (the headline and pipelining figures: placement is random,
# best kept, spread reported), one elsewhere (W=24 fills the HX8K and routes slowly). On
# UP5K only the two W=16 ROUND=1 headline builds (DSP and LUT-only) get several.
SYN_SEEDS_MAIN ?= 1 2 3
syn_seeds = $(if $(filter 16,$(call syn_w,$(1))),$(SYN_SEEDS_MAIN),1)

# Formal proofs (formal/run_formal.sh): every proof, then the summary docs/synth.md shows.
FORMAL_DEPS := $(SYN_RTL) $(wildcard formal/*.v formal/mut/*.v) formal/run_formal.sh
FORMAL_SUMMARY := $(BUILD)/formal/full/summary.md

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
	SF_SEEDS="$(call syn_seeds,$*)" syn/sf_synth.sh ice40 hx8k $(call syn_w,$*) $(call syn_r,$*) $@ $(call syn_p,$*)
$(SYN_OUT)/up5k-%.txt: $(SYN_DEPS) syn/sf_ice40_top.v syn/up5k_sg48.pcf | deps-synth
	@mkdir -p $(dir $@)
	SF_SEEDS="$(if $(filter W16-R1 W16-R1-MUL_DSP+1,$*),$(SYN_SEEDS_MAIN),1)" syn/sf_synth.sh ice40 up5k $(call syn_w,$*) $(call syn_r,$*) $@ $(call syn_p,$*)

# The report pastes in the full formal summary, so `make synth` also runs `make formal`.
docs/synth.md: $(SYN_RESULTS) $(FORMAL_SUMMARY) syn/synth_report.sh
	syn/synth_report.sh $(SYN_OUT) $@

synth: docs/synth.md

# Fast check for `make test`: generic synthesis of W=8 and W=16 has no latch, and the
# latch check itself fires on a module that has one.
test-synth: | deps-synth
	@syn/test_synth.sh

$(FORMAL_SUMMARY): $(FORMAL_DEPS) | deps-synth
	SF_FORMAL_OUT=$(BUILD)/formal/full formal/run_formal.sh

.PHONY: formal test-formal
formal: $(FORMAL_SUMMARY)

# The quick subset (W=8 chip proofs, W=8/16 sf_mul proofs, stream induction), each with its
# broken variant: about 80 s of CPU.
test-formal: | deps-synth
	@SF_FORMAL_OUT=$(BUILD)/formal/quick formal/run_formal.sh --quick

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
TESTS += test-synth test-formal
HELP_LINES += "make -j2 synth               Yosys + nextpnr-ice40 for every W/ROUND and pipelining point + make formal -> docs/synth.md (~20 min)"
HELP_LINES += "make formal                  Yosys sat proofs of the chip's arithmetic and stream protocol, each with a broken variant that must fail"
