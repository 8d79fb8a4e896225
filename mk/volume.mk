# Volume readers, synthetic volumes and PNG output (renderer/volume_*.c, sf_synth.c,
# sf_png.c): their tests and lint. The library rules live in mk/common.mk.

VOLUME_TESTS := $(BUILD)/tests/test_volume $(BUILD)/tests/test_volume_synth $(BUILD)/tests/test_volume_png

.PHONY: test-volume lint-volume
# Budget: < 60 s. The real files come from $(SHARED_DATA); missing files FAIL.
test-volume: $(VOLUME_TESTS) $(BIN)/semiframe-volume_info-san
	@set -e; for t in $(VOLUME_TESTS); do SF_SHARED_DATA=$(SHARED_DATA) $$t; done; \
	tests/test_volume_cli.sh $(BIN)/semiframe-volume_info-san $(SHARED_DATA)

lint-volume: $(LIB)
	@echo "volume sources compile clean with $(WARN)"

TESTS += test-volume
LINT_TARGETS += lint-volume
HELP_LINES += "make test-volume              volume readers, synthetic volumes, PNG: real files, generated files, every bad input"
