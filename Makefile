# semiframe — root Makefile.
# Each layer and each bench or flow owns one fragment in mk/; this file only holds the
# top-level targets.
# `make help` lists the targets.

.DEFAULT_GOAL := help
SHELL := /bin/bash

# Fragments bottom-up, as the layers are: a fragment may use what an earlier one defines.
MK_ORDER := layers common rtl cmodel volume renderer scene app tb sim syn formal fuzz mpi trade install house
include $(MK_ORDER:%=mk/%.mk)
include $(sort $(filter-out $(MK_ORDER:%=mk/%.mk),$(wildcard mk/*.mk)))

.PHONY: help deps test lint clean
help:
	@echo "semiframe — hierarchically composited ray-cast volume rendering (Malzbender 1990)"
	@echo
	@echo "  make sim [SCENE=scenes/x.ini]  render a scene, run it through the RTL chip tree, check every pixel"
	@echo "  make test                      every test; ends with 'N passed, N failed'"
	@echo "  make lint                      verilator -Wall and iverilog -g2005 on the RTL, C with -Wall -Wextra"
	@echo "  make deps                      check (and as root install) the tools and libraries"
	@echo "  make clean                     remove build/ and sim/out/"
	@printf "  %s\n" $(HELP_LINES)

deps:
	@scripts/deps.sh $(DEPS_ALL)
	@$(MAKE) --no-print-directory deps-cocotb

# Every fragment appends its test targets to TESTS; the runner runs each one,
# counts the PASS/FAIL lines it prints and ends with the one summary line.
test: deps
	@tests/run_all.sh --readme README.md $(TESTS)

lint: $(LINT_TARGETS)

clean:
	rm -rf $(BUILD) sim/out
