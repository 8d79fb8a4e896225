# mk/sim.mk — scenes, `semiframe render`, and `make sim` end to end (docs/sim.md).
#
#   make sim [SCENE=scenes/x.ini] [SIM_ARGS='--set image.width=64 --stalls']
#       render, cull the empty blocks, build (cached) the Verilator tree of exactly
#       the kept blocks, stream, compare every root pixel with the C model, write
#       sim/out/<scene>/{image.png,root.sfs,semiframes/,report.json}
#   make waves [SCENE=..] [WINDOW=x0,y0,x1,y1] [WAVES_FORMAT=vcd]
#       the same run with a wave dump of that pixel window + a GTKWave save file
#   make vectors
#       gate-array test vectors (tb/icarus format) + their Icarus replay
#
# The scene is the one source of W, ROUND, grid and mode: semiframe-sim reads it and
# passes them to the tree generator/build (tb/tree_build.sh) and the harness.

SCENE    ?=
SIM_ARGS ?=
SIM_BIN  := $(BIN)/semiframe-sim
RENDER_BIN := $(BIN)/semiframe-render
SIM_SCENE_ARG = $(if $(SCENE),$(SCENE),--default)
SIM_TOOLS := $(PROGS) $(BIN)/semiframe
# Scenes name shared volumes as $SHARED_DATA/...: the programs read it from the environment.
SIM_ENV = SHARED_DATA=$(SHARED_DATA)

.PHONY: sim render waves vectors test-sim test-scene-errors test-waves test-vectors

HELP_LINES += "make sim SCENE=scenes/x.ini        one scene end to end (SIM_ARGS='--set image.width=64 --stalls ...')"
HELP_LINES += "make render SCENE=scenes/x.ini     render only: block streams + C-model PNG, no RTL"

sim: $(SIM_TOOLS) | deps-c deps-hdl
	@$(SIM_ENV) $(SIM_BIN) $(SIM_SCENE_ARG) $(SIM_ARGS)

render: $(RENDER_BIN) | deps-c
	@$(SIM_ENV) $(RENDER_BIN) $(SIM_SCENE_ARG) $(SIM_ARGS)

# --- tests -----------------------------------------------------------------
TESTS += test-scene-errors test-sim

test-scene-errors: $(RENDER_BIN) $(SIM_BIN) | deps-c
	@BIN=$(BIN) tests/sim_badscene.sh

test-sim: $(SIM_TOOLS) $(SIM_BIN)-san | deps-c deps-hdl
	@$(SIM_ENV) BIN=$(BIN) nice tests/sim_e2e.sh

# --- waves -----------------------------------------------------------------
.PHONY: deps-waves
deps-waves:
	@scripts/deps.sh waves
WINDOW ?=
WAVES_FORMAT ?= fst
HELP_LINES += "make waves SCENE=.. WINDOW=x0,y0,x1,y1  FST (WAVES_FORMAT=vcd: VCD) of a pixel window + sim/<scene>.gtkw"
waves: $(SIM_TOOLS) | deps-c deps-hdl deps-waves
	@$(SIM_ENV) $(SIM_BIN) $(SIM_SCENE_ARG) --waves $(if $(WINDOW),--window $(WINDOW)) \
	  $(if $(filter vcd,$(WAVES_FORMAT)),--vcd) $(SIM_ARGS)

# The docs' screenshot: the default scene's save file opened in GTKWave headless.
HELP_LINES += "make waves-shot              docs/img/waves-default.png: GTKWave on the default scene's waves"
.PHONY: waves-shot
waves-shot: $(SIM_TOOLS) | deps-c deps-hdl deps-waves
	@$(SIM_ENV) $(SIM_BIN) --default --waves --quiet
	@scripts/gtkw_check.sh sim/default.gtkw docs/img/waves-default.png

TESTS += test-waves
test-waves: $(SIM_TOOLS) | deps-c deps-hdl deps-waves
	@BIN=$(BIN) nice tests/sim_waves.sh

# --- vectors ---------------------------------------------------------------
# The vector format and generator are the chip's (tb/icarus/chip_vec*.c,
# docs/vectors.md); sim/vectors.sh adds the scene's beats, the Icarus replay with a
# flipped-bit canary, and the toggle coverage of the chip (Verilator).
VEC_OUT ?= sim/out/vectors
HELP_LINES += "make vectors                       gate-array test vectors: one chip (+ scene beats) and a small tree, Icarus replay, toggle coverage"
VEC_TOOLS = $(CHIP_VECGEN) $(SIM_BIN) $(RENDER_BIN) $(BIN)/semiframe-treegen $(BUILD)/chip/treevec \
            $(BIN)/semiframe-vec $(BUILD)/chip/chip_topup
vectors: $(VEC_TOOLS) | deps-c deps-hdl
	@$(SIM_ENV) sim/vectors.sh $(CHIP_VECGEN) $(SIM_BIN) $(VEC_OUT)

TESTS += test-vectors
test-vectors: $(VEC_TOOLS) | deps-c deps-hdl
	@VEC_SCALE=1 VEC_SIZE=48x32 sim/vectors.sh $(CHIP_VECGEN) $(SIM_BIN) $(BUILD)/sim-test-vectors --no-cover

# The small-tree vector writer (tb/icarus/treevec.c) links the layers like bench C.
$(BUILD)/chip/treevec: $(BUILD)/obj/tb/icarus/treevec.o $(call libs_of,tb)
	@mkdir -p $(dir $@)
	$(CC) -o $@ $^ -lm

# Lint: the scene and pipeline C also pass -Wpedantic -Wconversion; the scripts parse.
SIM_C_SRCS := $(wildcard scene/*.c) app/sim.c app/render.c tests/test_scene.c tests/test_sim_metrics.c tb/icarus/treevec.c
SIM_SH_SRCS := sim/vectors.sh tests/sim_e2e.sh tests/sim_badscene.sh tests/sim_waves.sh
LINT_TARGETS += lint-sim
.PHONY: lint-sim
lint-sim: | deps-c
	@for f in $(SIM_C_SRCS); do $(CC) $(CSTD) $(WARN) $(ALL_INC) -Itests $(PKG_CFLAGS) -Wpedantic -Wconversion -Wno-sign-conversion -fsyntax-only $$f || exit 1; done
	@for f in $(SIM_SH_SRCS); do bash -n $$f || exit 1; done
	@echo "lint-sim: $(words $(SIM_C_SRCS)) C files clean (-Wall -Wextra -Wpedantic -Wconversion), $(words $(SIM_SH_SRCS)) scripts parse"
