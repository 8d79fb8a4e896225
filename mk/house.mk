# mk/house.mk — checks of the source tree as a whole: the layering of mk/layers.mk.

.PHONY: test-layers
TESTS += test-layers
test-layers:
	@tests/test_layers.sh
HELP_LINES += "make test-layers        every \#include follows mk/layers.mk (no upward include), with a canary"
