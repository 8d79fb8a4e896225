# mk/data.mk — the sample volumes of data/ (data/README.md): the shipped files' checksums
# and headers (make test), and once, with the originals at hand, that they render the
# same as the originals.
.PHONY: test-data check-data-originals
TESTS += test-data
test-data: $(BIN)/semiframe-volume_info-san
	@mkdir -p $(BUILD)/tests
	@tests/test_data.sh shipped $(BIN)
HELP_LINES += "make test-data                  data/: checksums as data/README.md lists them, dims, types, ranges"
check-data-originals: $(BIN)/semiframe-render $(BIN)/semiframe-volume_info
	@mkdir -p $(BUILD)/tests
	@tests/test_data.sh originals $(BIN) $(SHARED_DATA)
HELP_LINES += "make check-data-originals       with SHARED_DATA holding the originals: scenes render the same from data/"
