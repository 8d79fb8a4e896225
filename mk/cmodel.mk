# mk/cmodel.mk — the C model's own tests: the arithmetic, the chip's two models, the
# tree and the numerical extremes (docs/chip.md, docs/tree.md, docs/error-model.md).
#
#   make test-arith          sf_mul against exact integer division, every pair, W = 8..12
#   make test-arith-long     the same at W = 16 (4.3e9 pairs a rounding mode; minutes)
#   make test-chip-model     the stream-level and cycle-accurate chip models against each other
#   make test-tree           the tree's C model, its k-d hierarchy and front bits
#   make test-extremes-*     rounding, the C <= 1-T invariant, drift in 1024-leaf trees

CMODEL_TESTS := test_arith test_chip_model test_tree test_extremes_arith test_extremes_tree
$(foreach t,$(CMODEL_TESTS),$(eval $(call C_TEST,$(t),cmodel)))

.PHONY: test-arith test-arith-long test-chip-model test-tree test-extremes-arith test-extremes-tree
TESTS += test-arith test-chip-model test-tree test-extremes-arith test-extremes-tree
test-arith: $(BUILD)/tests/test_arith
	@$<
test-chip-model: $(BUILD)/tests/test_chip_model
	@$<
test-tree: $(BUILD)/tests/test_tree
	@$<
test-extremes-arith: $(BUILD)/tests/test_extremes_arith
	@$<
test-extremes-tree: $(BUILD)/tests/test_extremes_tree
	@$<

# W = 16 is 8.6e9 multiplies: an -O2 build without sanitizers, behind its own target.
$(BUILD)/cmodel/test_arith_fast: tests/test_arith.c $(call libs_of,cmodel) | deps-c
	@mkdir -p $(dir $@)
	$(CC) $(CSTD) $(WARN) -O2 $(ALL_INC) -o $@ $^ -lm
test-arith-long: $(BUILD)/cmodel/test_arith_fast
	@nice $< --w 16

HELP_LINES += "make test-arith         sf_mul vs exact division, every pair W=8..12"
HELP_LINES += "make test-arith-long    the same at W=16 (4.3e9 pairs a rounding mode)"
HELP_LINES += "make test-chip-model    the chip's stream-level and cycle-accurate C models agree"
HELP_LINES += "make test-extremes-arith  rounding, C<=1-T invariant (10^7 inputs), quantization"
HELP_LINES += "make test-extremes-tree   identity, absorption, invariant, drift at every node of 1024-leaf trees"
