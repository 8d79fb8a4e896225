# mk/trade.mk — the speed-for-accuracy study (`make trade`, docs/trade.md) and its
# reproducibility test.

# The study's figures reproduce (two runs of a tiny scene agree once timings are blanked),
# run with the sanitized build of semiframe trade so its memory handling is checked too.
.PHONY: test-trade-repro
TESTS += test-trade-repro
test-trade-repro: $(BIN)/semiframe-trade-san
	TRADE_BIN=$< tests/test_trade_repro.sh
HELP_LINES += "make test-trade-repro          semiframe trade figures reproduce run to run (and a changed knob shows)"

# ---- the study (NOT in make test: it takes many minutes) ----------------------------
# make trade [SCENE=scenes/x.ini] [REPS=3] [TRADE_SETS='--set image.width=128 ...']
.PHONY: trade deps-plot
deps-plot:
	@scripts/deps.sh plot
trade: $(BIN)/semiframe-trade $(BIN)/semiframe-sim $(BIN)/semiframe-treegen | deps-c deps-plot
	SHARED_DATA=$(SHARED_DATA) scripts/trade/run.sh $(SCENE)
HELP_LINES += "make trade [SCENE=..]          speed-for-accuracy study -> docs/trade.md + docs/trade/*.png (minutes)"

# ---- lint: the trade study's C under clang too, its shell scripts, its Icarus bench ----
TRADE_C := app/trade.c $(wildcard tests/test_extremes_*.c)
.PHONY: lint-trade
LINT_TARGETS += lint-trade
lint-trade: $(BIN)/semiframe-treegen | deps-c
	@set -e; if command -v clang >/dev/null; then for f in $(TRADE_C); do \
	  clang $(CSTD) $(WARN) -Itests $(ALL_INC) $(PKG_CFLAGS) -fsyntax-only $$f; done; fi; \
	for f in scripts/trade/*.sh; do bash -n $$f; done; \
	mkdir -p $(BUILD)/trade/lint; $(BIN)/semiframe-treegen --grid 2x1x1 --out $(BUILD)/trade/lint/sf_tree.v; \
	out=$$($(IVERILOG) -o $(BUILD)/trade/lint/tb.vvp -s icarus_tree_tb -Irtl rtl/*.v \
	  $(BUILD)/trade/lint/sf_tree.v scripts/trade/icarus_tree_tb.v 2>&1); \
	if [ -n "$$out" ]; then echo "$$out"; echo "lint-trade: iverilog warnings"; exit 1; fi; \
	echo "lint-trade: clang -Wall -Wextra -Werror (when installed), bash -n, iverilog -g2005 -Wall clean"
