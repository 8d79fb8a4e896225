# trade.mk — the speed-for-accuracy part (issue 6): the numerical-extremes tests
# (in `make test`) and `make trade`, the trade study that writes docs/trade.md.

# ---- numerical extremes, in `make test` -------------------------------------------
.PHONY: test-extremes-arith
TESTS += test-extremes-arith
test-extremes-arith: $(BUILD)/tests/test_extremes_arith
	$<

HELP_LINES += "make test-extremes-arith       rounding, C<=1-T invariant (10^7 inputs), quantization"
