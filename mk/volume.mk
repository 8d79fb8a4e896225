# Volume readers, synthetic volumes and PNG output (renderer/volume_*.c, sf_synth.c,
# sf_png.c): their tests and lint. The library rules live in mk/common.mk.

VOLUME_TESTS := $(BUILD)/tests/test_volume $(BUILD)/tests/test_volume_synth $(BUILD)/tests/test_volume_png

.PHONY: test-volume lint-volume
# Budget: < 60 s. The real files come from $(SHARED_DATA); missing files FAIL.
test-volume: $(VOLUME_TESTS) $(BIN)/semiframe-volume_info-san
	@rc=0; for t in $(VOLUME_TESTS); do SF_SHARED_DATA=$(SHARED_DATA) $$t || rc=1; done; \
	tests/test_volume_cli.sh $(BIN)/semiframe-volume_info-san $(SHARED_DATA) || rc=1; exit $$rc

VOLUME_SRCS := $(wildcard renderer/volume_*.c) renderer/sf_synth.c renderer/sf_png.c
# gcc builds them with -Werror for the library; clang (when present) gets a second look.
lint-volume: $(LIB)
	@if command -v clang >/dev/null; then \
	  for f in $(VOLUME_SRCS) $(wildcard tests/test_volume*.c); do \
	    clang $(CSTD) $(WARN) -Itests $(INCLUDES) $(PKG_CFLAGS) -fsyntax-only $$f || exit 1; done; \
	  echo "lint-volume: gcc and clang -Wall -Wextra -Werror clean"; \
	else echo "lint-volume: gcc -Wall -Wextra -Werror clean (clang not installed)"; fi

TESTS += test-volume
LINT_TARGETS += lint-volume
HELP_LINES += "make test-volume              volume readers, synthetic volumes, PNG: real files, generated files, every bad input"
