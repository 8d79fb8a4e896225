# mpi.mk — `semiframe mpi`: the renderer and the chip tree over MPI ranks (docs/mpi.md).
# Built with mpicc from mpi/*.c against the layers' libraries; nothing else in the build
# needs MPI, so every other target works on a machine without it.

MPI_SRCS := $(wildcard mpi/*.c)
MPI_HDRS := $(wildcard mpi/*.h)
MPICC    := mpicc
MPI_BIN  := $(BIN)/semiframe-mpi
# As root, Open MPI refuses to start without these; --oversubscribe lets 4 ranks share 2 cores.
MPIRUN   := mpirun $(if $(filter 0,$(shell id -u)),--allow-run-as-root) --oversubscribe
# No CMA single-copy between ranks on this kind of machine (containers forbid ptrace).
export OMPI_MCA_btl_vader_single_copy_mechanism := none

.PHONY: mpi deps-mpi test-mpi lint-mpi bench-mpi
$(MPI_BIN) $(MPI_BIN)-san lint-mpi: LAYER_INC := $(call layer_inc,mpi)
deps-mpi:
	@scripts/deps.sh mpi

mpi: $(MPI_BIN) $(BIN)/semiframe-render $(BIN)/semiframe
HELP_LINES += "make mpi                        build semiframe-mpi (Open MPI): blocks per rank, tree composite across ranks"

$(MPI_BIN): $(MPI_SRCS) $(MPI_HDRS) $(LIBS) | deps-mpi
	@mkdir -p $(BIN)
	$(MPICC) $(CFLAGS) -o $@ $(MPI_SRCS) $(LIBS) $(LDLIBS)

# Sanitized twin (ASan+UBSan over libsf-san.a), used by some of test-mpi's runs.
$(MPI_BIN)-san: $(MPI_SRCS) $(MPI_HDRS) $(LIBS_SAN) | deps-mpi
	@mkdir -p $(BIN)
	$(MPICC) $(CFLAGS_SAN) -o $@ $(MPI_SRCS) $(LIBS_SAN) $(LDLIBS)

TESTS += test-mpi
test-mpi: mpi $(MPI_BIN)-san $(BIN)/semiframe-volume_info
	@MPIRUN="$(MPIRUN)" BIN=$(BIN) SHARED_DATA=$(SHARED_DATA) tests/mpi/test_mpi.sh
HELP_LINES += "make test-mpi                   1..4 ranks (uneven maps too) bit-identical to one process; bytes read per rank"

LINT_TARGETS += lint-mpi
lint-mpi: | deps-mpi
	@for f in $(MPI_SRCS); do $(MPICC) $(CFLAGS) -Wpedantic -fsyntax-only $$f || exit 1; done
	@bash -n tests/mpi/test_mpi.sh && bash -n tests/mpi/scaling.sh && bash -n mpi/mpi_rtl.sh
	@echo "lint-mpi: $(words $(MPI_SRCS)) files clean"

# The scaling table of docs/mpi.md (render/composite time against ranks).
bench-mpi: mpi
	@MPIRUN="$(MPIRUN)" BIN=$(BIN) SHARED_DATA=$(SHARED_DATA) nice tests/mpi/scaling.sh
HELP_LINES += "make bench-mpi                  scaling table: render/composite ms, bytes read/moved against 1..4 ranks"

# Optional RTL stage: the ranks' leaves through the Verilator tree (cached builds of
# tb/tree_build.sh), root compared with the distributed root. make mpi-sim [SCENE=x.ini]
# [MPI_RANKS=3] [MPI_ARGS=...]
MPI_RANKS ?= 3
MPI_ARGS  ?=
.PHONY: mpi-sim test-mpi-rtl
mpi-sim: mpi | deps-hdl
	@out=sim/out/mpi-sim; rm -rf $$out; \
	$(MPIRUN) -n $(MPI_RANKS) $(MPI_BIN) $(if $(SCENE),$(SCENE),--default) $(MPI_ARGS) --write-leaves --out $$out && \
	mpi/mpi_rtl.sh $$out
HELP_LINES += "make mpi-sim [SCENE=x.ini]      semiframe-mpi on MPI_RANKS ranks, then its leaves through the Verilator tree"

TESTS += test-mpi-rtl
test-mpi-rtl: mpi | deps-hdl
	@set -e; d=build/mpi-test-rtl; rm -rf $$d; \
	for s in default:--default mr:scenes/mr_head.ini; do \
	  $(MPIRUN) -n 3 $(MPI_BIN) $${s#*:} --set image.width=64 --set image.height=64 --set render.threads=1 \
	    --orbit 2 --assign roundrobin --write-leaves --out $$d/$${s%%:*} >$$d.$${s%%:*}.log 2>&1 || \
	    { echo "FAIL test-mpi-rtl: semiframe-mpi $${s#*:}"; exit 1; }; \
	  mpi/mpi_rtl.sh $$d/$${s%%:*} --canary; \
	done
HELP_LINES += "make test-mpi-rtl               the ranks' leaves (volume + Z mode) through the Verilator tree == distributed root"
