# mk/rtl.mk — the chip's RTL (rtl/, docs/chip.md): its file lists and its lint.
#
# rtl/sf_comp.files is the one list of the chip's sources, rtl/checkers.files the
# protocol monitors'; everything that compiles the chip reads them.

rtl_list = $(addprefix rtl/,$(shell sed -e '/^\#/d' -e '/^$$/d' rtl/$(1)))
CHIP_RTL  := $(call rtl_list,sf_comp.files)
CHECK_RTL := $(call rtl_list,checkers.files)
RTL_SRCS  := $(CHIP_RTL) $(CHECK_RTL)

# Lint: every rtl/*.v with itself as the top, sf_comp/sf_mul at every W and ROUND,
# the bench tops and the benchmark's floor chips; then Icarus over all of rtl/ (any
# warning fails).
FLOOR_SRCS := $(wildcard tb/floor/*/sf_comp.v)
.PHONY: lint-rtl
LINT_TARGETS += lint-rtl
lint-rtl: | deps-hdl
	@set -e; for f in $(RTL_SRCS); do \
	  $(VERILATOR) --lint-only -Wall -Irtl --top-module $$(basename $$f .v) $$f; done; \
	for w in 8 12 16 24; do for r in 0 1; do \
	  $(VERILATOR) --lint-only -Wall -Irtl -GW=$$w -GROUND=$$r rtl/sf_comp.v; \
	  $(VERILATOR) --lint-only -Wall -Irtl -GW=$$w -GROUND=$$r -GMUL_DSP=1 rtl/sf_comp.v; \
	  $(VERILATOR) --lint-only -Wall -Irtl -GW=$$w -GROUND=$$r -GMUL_LEVELS=2 rtl/sf_mul.v; done; done; \
	$(VERILATOR) --lint-only -Wall -Irtl tb/chip_top.v; \
	$(VERILATOR) --lint-only -Wall -Irtl -DCHIP_TOP_PLAIN tb/chip_top.v; \
	$(VERILATOR) --lint-only -Wall -Irtl -GCHECK_FRAME=0 rtl/sf_comp_checked.v; \
	for f in $(FLOOR_SRCS); do $(VERILATOR) --lint-only -Wall -Irtl -I$$(dirname $$f) $$f rtl/sf_skid.v --top-module sf_comp; \
	  out=$$($(IVERILOG) -o /dev/null -I$$(dirname $$f) -s sf_comp $$f rtl/sf_skid.v 2>&1); \
	  if [ -n "$$out" ]; then echo "$$out"; echo "lint-rtl: iverilog warnings ($$f)"; exit 1; fi; done; \
	out=$$($(IVERILOG) -o /dev/null $(RTL_SRCS) 2>&1); \
	if [ -n "$$out" ]; then echo "$$out"; echo "lint-rtl: iverilog warnings"; exit 1; fi; \
	echo "lint-rtl: verilator -Wall and iverilog -g2005 -Wall clean on $(words $(RTL_SRCS)) files and the $(words $(FLOOR_SRCS)) benchmark floor chips"
HELP_LINES += "make lint-rtl           verilator -Wall + iverilog -g2005 -Wall on rtl/*.v"

# Every illegal parameter stops elaboration in each tool; the RTL's defaults are the C
# model's (tests/test_params.sh).
.PHONY: test-params
TESTS += test-params
HELP_LINES += "make test-params             illegal sf_comp/sf_mul parameters stop Verilator, Icarus and Yosys; defaults = the C model's"
test-params: | deps-hdl deps-synth
	@tests/test_params.sh
