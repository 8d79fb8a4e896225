# mk/fault.mk — stuck-at fault grading of the vector sets on the chip's gate-level
# netlist (docs/fault.md; the coverage report is docs/vectors.md, "Fault coverage").
#
#   make faultsim         the W=16 ROUND=1 netlist (syn/sf_gates.sh), every set of
#                         make vectors graded (semiframe faultsim), the report regenerated
#   make bench-faultsim   faults x cycles per second and the production set's wall time
#   make test-faultsim    the grader on a hand-countable netlist with known answers,
#                         its canaries, and a sampled cross-check on the chip (seconds)

FAULT_DIR  := $(BUILD)/fault
FAULT_W    ?= 16
FAULT_R    ?= 1
FAULT_NET  := $(FAULT_DIR)/sf_comp_w$(FAULT_W)r$(FAULT_R).json
FAULT_BIN  := $(BIN)/semiframe-faultsim
FAULT_JOBS ?= 2

$(FAULT_NET): $(CHIP_RTL) rtl/sf_comp.files syn/sf_gates.sh | deps-synth
	@mkdir -p $(dir $@)
	nice syn/sf_gates.sh $(FAULT_W) $(FAULT_R) $@

.PHONY: faultsim bench-faultsim test-faultsim fault-netlist
fault-netlist: $(FAULT_NET)
faultsim: $(FAULT_NET) $(FAULT_BIN) | deps-plot
	@[[ -f $(VEC_OUT)/all_w$(FAULT_W)r$(FAULT_R)/meta.txt ]] || $(MAKE) --no-print-directory vectors
	@FAULT_JOBS=$(FAULT_JOBS) nice scripts/fault/grade.sh $(FAULT_BIN) $(FAULT_NET) $(VEC_OUT) $(FAULT_DIR)/grade
HELP_LINES += "make faultsim                  stuck-at fault coverage of every vector set on the W=16 gate netlist; docs/vectors.md report"

bench-faultsim: $(FAULT_NET) $(FAULT_BIN)
	@[[ -f $(VEC_OUT)/all_w$(FAULT_W)r$(FAULT_R)/meta.txt ]] || $(MAKE) --no-print-directory vectors
	@nice scripts/fault/bench.sh $(FAULT_BIN) $(FAULT_NET) $(VEC_OUT)
HELP_LINES += "make bench-faultsim            fault simulation speed: faults x cycles per second, production-set wall time"

TESTS += test-faultsim
test-faultsim: $(BIN)/semiframe-faultsim-san $(FAULT_BIN) | deps-synth deps-hdl
	@BIN=$(BIN) tests/test_faultsim.sh

# The top-up vector writer (tb/icarus/chip_topup.c) links like the other bench C.
FAULT_TOPUP := $(CHIP_BUILD)/chip_topup
$(FAULT_TOPUP): $(BUILD)/obj/tb/icarus/chip_topup.o $(BUILD)/obj/tb/icarus/chip_vec.o $(TB_LIBS)
	@mkdir -p $(dir $@)
	$(CC) -o $@ $^ -lm
