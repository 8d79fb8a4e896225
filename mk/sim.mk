# mk/sim.mk — scenes, `semiframe render`, and `make sim` end to end (docs/sim.md).
#
#   make sim [SCENE=scenes/x.ini]       render, cull, build/cache the Verilator tree for
#                                        the kept blocks, stream, check every pixel, report
#   make waves [SCENE=..] [WINDOW=..]    FST (or VCD) of a pixel window + GTKWave save file
#   make vectors                         gate-array test vectors + Icarus replay
#
# The scene is the one source of W, ROUND, grid and mode: the driver reads it and
# passes them on to the tree generator and the harness.

SCENE    ?=
SIM_OUT  ?= sim/out
SIM_ARGS ?=
SIM_BIN  := $(BIN)/semiframe-sim
RENDER_BIN := $(BIN)/semiframe-render

.PHONY: sim waves vectors test-scene test-sim

HELP_LINES += "make sim SCENE=scenes/x.ini  (SIM_ARGS='--set image.width=64 ...') one scene end to end"

# --- tests -----------------------------------------------------------------
TESTS += test-scene
test-scene: $(BUILD)/tests/test_scene
	@$<
