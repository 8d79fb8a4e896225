# mk/formal.mk — Yosys sat proofs of the chip's arithmetic and stream protocol, each with
# a broken variant that must fail (formal/, docs/formal.md).

# Formal proofs (formal/run_formal.sh): every proof, then its report docs/formal.md.
FORMAL_DEPS := $(CHIP_RTL) $(wildcard formal/*.v formal/mut/*.v) formal/run_formal.sh
FORMAL_SUMMARY := $(BUILD)/formal/full/summary.md

$(FORMAL_SUMMARY): $(FORMAL_DEPS) | deps-synth
	SF_FORMAL_OUT=$(BUILD)/formal/full formal/run_formal.sh

docs/formal.md: $(FORMAL_SUMMARY)
	cp $< $@

.PHONY: formal test-formal
formal: docs/formal.md

# The quick subset (W=8 chip proofs, W=8/16 sf_mul proofs, stream induction), each with its
# broken variant: about 80 s of CPU.
test-formal: | deps-synth
	@SF_FORMAL_OUT=$(BUILD)/formal/quick formal/run_formal.sh --quick

TESTS += test-formal
HELP_LINES += "make formal                  Yosys sat proofs of the chip's arithmetic and stream protocol, each with a broken variant that must fail"
