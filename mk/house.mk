# mk/house.mk — checks of the source tree as a whole: the layering of mk/layers.mk and
# the length of every function.

.PHONY: test-layers
TESTS += test-layers
# Every C and C++ source of the project (not build/), for the function length rule.
HOUSE_SOURCES = $(shell find app bench cmodel fault mpi renderer scene study syn tb tests util vectors volume \
                  \( -name '*.c' -o -name '*.cpp' -o -name '*.h' \) -not -path '*/corpus/*' | sort)
test-layers:
	@tests/test_layers.sh; rc=$$?; tests/fn_length.sh --exempt tests/fn_length_exempt.txt 100 $(HOUSE_SOURCES) || rc=1; exit $$rc
HELP_LINES += "make test-layers        every \#include follows mk/layers.mk (no upward include); no function over 100 lines; with canaries"
