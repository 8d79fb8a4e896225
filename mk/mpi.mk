# mpi.mk — `semiframe mpi`: the renderer and the chip tree over MPI ranks (docs/mpi.md).
# Built with mpicc from mpi/*.c against build/libsf.a; nothing else in the build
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
deps-mpi:
	@scripts/deps.sh mpi

mpi: $(MPI_BIN) $(BIN)/semiframe-render $(BIN)/semiframe
HELP_LINES += "make mpi                        build semiframe-mpi (Open MPI): blocks per rank, tree composite across ranks"

$(MPI_BIN): $(MPI_SRCS) $(MPI_HDRS) $(LIB) | deps-mpi
	@mkdir -p $(BIN)
	$(MPICC) $(CFLAGS) -Impi -o $@ $(MPI_SRCS) $(LIB) $(LDLIBS)

TESTS += test-mpi
test-mpi: mpi $(BIN)/semiframe-volume_info
	@MPIRUN="$(MPIRUN)" BIN=$(BIN) SHARED_DATA=$(SHARED_DATA) tests/mpi/test_mpi.sh
HELP_LINES += "make test-mpi                   1..4 ranks (uneven maps too) bit-identical to one process; bytes read per rank"

LINT_TARGETS += lint-mpi
lint-mpi: | deps-mpi
	@for f in $(MPI_SRCS); do $(MPICC) $(CFLAGS) -Impi -Wpedantic -fsyntax-only $$f || exit 1; done
	@bash -n tests/mpi/test_mpi.sh && bash -n tests/mpi/scaling.sh
	@echo "lint-mpi: $(words $(MPI_SRCS)) files clean"

# The scaling table of docs/mpi.md (render/composite time against ranks).
bench-mpi: mpi
	@MPIRUN="$(MPIRUN)" BIN=$(BIN) SHARED_DATA=$(SHARED_DATA) nice tests/mpi/scaling.sh
HELP_LINES += "make bench-mpi                  scaling table: render/composite ms, bytes read/moved against 1..4 ranks"
