# mk/cocotb.mk — the cocotb bench (tb/cocotb/): one sf_comp and a four-leaf tree driven
# by cocotbext-axi sources and sinks under Icarus, every beat against the C model
# (docs/chip.md, "Verification").
#
#   make deps-cocotb   Debian's python3-venv + Icarus, then build/venv with the pinned
#                      packages of tb/cocotb/requirements.txt (pip, from PyPI)
#   make test-cocotb   the benches and their canary

COCOTB_DIR  := $(BUILD)/cocotb
COCOTB_VENV := $(BUILD)/venv
COCOTB_LIB  := $(COCOTB_DIR)/libsfpy.so
COCOTB_TREE := $(COCOTB_DIR)/sf_tree_2x2x1.v

.PHONY: deps-cocotb test-cocotb
deps-cocotb: $(COCOTB_VENV)/.installed
$(COCOTB_VENV)/.installed: tb/cocotb/requirements.txt
	@scripts/deps.sh cocotb
	@rm -rf $(COCOTB_VENV)
	@/usr/bin/python3 -m venv $(COCOTB_VENV)
	@$(COCOTB_VENV)/bin/pip install -q --disable-pip-version-check -r $< || \
	  { echo "deps-cocotb: pip could not install tb/cocotb/requirements.txt; run: $(COCOTB_VENV)/bin/pip install -r $<" >&2; exit 1; }
	@touch $@

# The C model as a shared library for ctypes (tb/cocotb/sfpy.c; every cmodel and util
# source, compiled position-independent).
$(COCOTB_LIB): tb/cocotb/sfpy.c $(wildcard cmodel/*.c cmodel/*.h util/*.c util/*.h) | deps-c
	@mkdir -p $(dir $@)
	$(CC) $(CSTD) $(WARN) -O1 -shared -fPIC -Icmodel -Iutil -o $@ tb/cocotb/sfpy.c $(wildcard cmodel/*.c util/*.c) -lm

$(COCOTB_TREE): $(BIN)/semiframe-treegen
	@mkdir -p $(dir $@)
	@$< --grid 2x2x1 --w 16 --round 1 --out $@

TESTS += test-cocotb
HELP_LINES += "make test-cocotb            cocotb + cocotbext-axi benches (chip, 2x2x1 tree) on Icarus vs the C model, with a canary"
test-cocotb: $(COCOTB_VENV)/.installed $(COCOTB_LIB) $(COCOTB_TREE) | deps-hdl
	@SF_PY_LIB=$(abspath $(COCOTB_LIB)) nice $(COCOTB_VENV)/bin/python tb/cocotb/run.py \
	  $(abspath $(COCOTB_DIR)) $(abspath $(COCOTB_TREE)) --canary
