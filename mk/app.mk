# mk/app.mk — the programs (app/: one file each, `semiframe CMD`): their command-line
# tests and the bad-input table (docs/reliability.md).

# ---- Bad inputs -----------------------------------------------------------------
# Every bad-input class of docs/reliability.md against the sanitized programs: exit
# 1 or 2, one line on stderr naming the input, no sanitizer report. Writes the
# doc's table to build/reliab/bad_inputs.md.
BAD_PROGS := $(BIN)/semiframe-stream-san $(BIN)/semiframe-volume_info-san $(BIN)/semiframe-render-san \
             $(BIN)/semiframe-vec-san
.PHONY: test-bad-inputs
test-bad-inputs: $(BAD_PROGS)
	@tests/reliab/bad_inputs.sh $(BAD_PROGS)

TESTS += test-bad-inputs
HELP_LINES += "make test-bad-inputs           every bad-input class: non-zero exit, one line naming the input, no crash"

# ---- the command line -------------------------------------------------------------
# A table of invocations of every program: exit codes, --help, --version, --opt=value.
.PHONY: test-cli
TESTS += test-cli
test-cli: $(PROGS) $(BIN)/semiframe
	@BIN=$(BIN) tests/test_cli.sh
HELP_LINES += "make test-cli                  every program: exit codes 0/1/2, --help, --version, --opt=value, --"
