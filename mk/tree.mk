# mk/tree.mk — the compositing tree (issue 3, docs/tree.md): the C model of the tree,
# the RTL tree generator, the stream tool, the Verilator tree harness, their tests
# and the benchmark.
#
# The tree's programs and harness link only the C files they need (TREE_CORE), not
# all of build/libsf.a, so that a half-finished file elsewhere in the library does
# not stop the tree from building; the same sources also go into libsf.a as usual.

TREE_DIR   := $(BUILD)/tree
TREE_CORE  := cmodel/sf_err.c cmodel/sf_kd.c cmodel/sf_kd_text.c cmodel/sf_frame.c cmodel/sf_file.c \
              cmodel/sf_tree.c cmodel/sf_randframe.c
TREE_OBJS     := $(TREE_CORE:%.c=$(BUILD)/obj/%.o)
TREE_OBJS_SAN := $(TREE_CORE:%.c=$(BUILD)/obj-san/%.o)
TREE_HDRS  := $(wildcard cmodel/*.h tb/tree_tb.h tb/tree_bus.h tests/*.h)

# Harness logic (C, compiled by gcc), two flavours: -O2 for the tests' builds,
# -O3 -march=native for the benchmark's.
$(TREE_DIR)/obj-test/tree_tb.o: tb/tree_tb.c $(TREE_HDRS) | deps-c
	@mkdir -p $(dir $@)
	$(CC) $(CSTD) $(WARN) -O2 -g $(INCLUDES) -Itb -c $< -o $@
$(TREE_DIR)/obj-fast/tree_tb.o: tb/tree_tb.c $(TREE_HDRS) | deps-c
	@mkdir -p $(dir $@)
	$(CC) $(CSTD) $(WARN) -O3 -march=native $(INCLUDES) -Itb -c $< -o $@
$(TREE_DIR)/obj-fast/cmodel/%.o: cmodel/%.c $(TREE_HDRS) | deps-c
	@mkdir -p $(dir $@)
	$(CC) $(CSTD) $(WARN) -O3 -march=native $(INCLUDES) -c $< -o $@
$(TREE_DIR)/libtree-test.a: $(TREE_OBJS) $(TREE_DIR)/obj-test/tree_tb.o
	@mkdir -p $(dir $@)
	rm -f $@ && ar rcs $@ $^
$(TREE_DIR)/libtree-fast.a: $(TREE_CORE:cmodel/%.c=$(TREE_DIR)/obj-fast/cmodel/%.o) $(TREE_DIR)/obj-fast/tree_tb.o
	@mkdir -p $(dir $@)
	rm -f $@ && ar rcs $@ $^

# The tree's own copies of its programs (the same sources as build/bin/semiframe-*),
# plain and sanitized, for the tests and tb/tree_build.sh.
$(TREE_DIR)/tools/%: cmodel/%_main.c $(TREE_OBJS) $(TREE_HDRS) | deps-c
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS) -o $@ $< $(TREE_OBJS) -lm
$(TREE_DIR)/tools/%-san: cmodel/%_main.c $(TREE_OBJS_SAN) $(TREE_HDRS) | deps-c
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS_SAN) -o $@ $< $(TREE_OBJS_SAN) -lm

.PHONY: tree-tools
tree-tools: $(TREE_DIR)/tools/treegen $(TREE_DIR)/tools/stream $(TREE_DIR)/tools/treegen-san \
            $(TREE_DIR)/tools/stream-san $(TREE_DIR)/libtree-test.a $(TREE_DIR)/libtree-fast.a

# C tests of the tree, linked with the tree's objects only.
$(BUILD)/tests/test_tree: tests/test_tree.c $(TREE_OBJS_SAN) $(TREE_HDRS) | deps-c
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS_SAN) -Itests -o $@ $< $(TREE_OBJS_SAN) -lm

.PHONY: test-tree test-tree-tools test-tree-sim lint-tree bench-tree
test-tree: $(BUILD)/tests/test_tree
	$(BUILD)/tests/test_tree

test-tree-tools: tree-tools
	tests/test_tree_tools.sh

test-tree-sim: tree-tools deps-hdl
	TREE_NO_MAKE=1 nice tests/test_tree_sim.sh

lint-tree: tree-tools deps-hdl
	TREE_NO_MAKE=1 tests/test_tree_lint.sh

bench-tree: tree-tools deps-hdl
	TREE_NO_MAKE=1 tb/tree_bench.sh

TESTS += test-tree test-tree-tools test-tree-sim
LINT_TARGETS += lint-tree
HELP_LINES += "make test-tree-sim            the RTL tree against the C model (Verilator), every topology and view"
HELP_LINES += "make bench-tree               tree simulation speed, 8 and 64 leaves at 1024x1024"
HELP_LINES += "CHIPS=\"rtl minimal comb null\" make bench-tree  the same, the chip against the floor chips of tb/floor"
