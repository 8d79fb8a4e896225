# peers.mk — `make bench-peers`: the ray caster against VTK's fixed-point ray caster
# and VolPack's shear-warp on one workload (docs/renderer.md, "Against VTK and VolPack").
# Not in `make test`: it installs the peers and takes minutes (test-peers-inputs is).

PEERS_DIR := $(BUILD)/peers
PEERS_SF  := $(PEERS_DIR)/sf_peer
PEERS_VP  := $(PEERS_DIR)/volpack_peer

.PHONY: bench-peers deps-peers lint-peers
deps-peers:
	@scripts/deps.sh peers

$(PEERS_SF): LAYER_INC := $(ALL_INC)
$(PEERS_SF): bench/peers/sf_peer.c bench/peers/frame_times.h bench/peers/peer_cameras.h $(call libs_of,renderer) | deps-c
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS) -o $@ $(filter-out %.h,$^) $(LDLIBS)

# The harness under ASan and UBSan for its input checks (in `make test`; no peer needed)
$(PEERS_SF)-san: LAYER_INC := $(ALL_INC)
$(PEERS_SF)-san: bench/peers/sf_peer.c bench/peers/frame_times.h bench/peers/peer_cameras.h $(call libs_san_of,renderer) | deps-c
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS_SAN) -o $@ $(filter-out %.h,$^) $(LDLIBS)
.PHONY: test-peers-inputs
TESTS += test-peers-inputs
test-peers-inputs: $(PEERS_SF)-san
	@tests/test_peers_inputs.sh $(PEERS_SF)-san
HELP_LINES += "make test-peers-inputs       the peer harness's case and frame checks (sanitized)"

# VolPack's header predates prototypes-everywhere C: the harness is plain C11 with
# the project's warnings, the library is Debian's static one.
$(PEERS_VP): bench/peers/volpack_peer.c bench/peers/frame_times.h bench/peers/peer_cameras.h | deps-c deps-peers
	@mkdir -p $(dir $@)
	$(CC) $(CSTD) $(WARN) $(OPT) -o $@ $< -lvolpack -lm

# make bench-peers [PEERS_VOLUME=path/to/8bit.vol] [PEERS_REPS=3] [PEERS_ONLY="ct_head ml256"]
PEERS_VOLUME ?=
PEERS_REPS ?= 3
PEERS_ONLY ?=
bench-peers: $(PEERS_SF) $(PEERS_VP) | deps-peers
	@echo "# make bench-peers: $$(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ *//'), $$(nproc) CPUs, load $$(cut -d' ' -f1-3 /proc/loadavg); $$($(CC) --version | head -1); VTK $$(/usr/bin/python3 -c 'import vtkmodules.vtkCommonCore as c; print(c.vtkVersion.GetVTKVersion())'); VolPack $$(dpkg-query -W -f '$${Version}' libvolpack1-dev)"
	SF_PEER=$(PEERS_SF) VOLPACK_PEER=$(PEERS_VP) OUT=$(PEERS_DIR) SHARED_DATA=$(SHARED_DATA) \
	  REPS=$(PEERS_REPS) ONLY="$(PEERS_ONLY)" VOLUMES="$(PEERS_VOLUME)" \
	  xvfb-run -a -s "-screen 0 1024x768x24" bench/peers/run.sh
HELP_LINES += "make bench-peers [PEERS_VOLUME=f] ms/frame and PSNR: semiframe vs VTK FP ray caster vs VolPack (minutes)"

LINT_TARGETS += lint-peers
lint-peers: LAYER_INC := $(ALL_INC)
lint-peers: | deps-c
	@$(CC) $(CFLAGS) -Wpedantic -Wconversion -Wno-sign-conversion -fsyntax-only bench/peers/sf_peer.c
	@bash -n bench/peers/run.sh
	@/usr/bin/python3 -c 'import ast,sys; ast.parse(open(sys.argv[1]).read())' bench/peers/vtk_peer.py
	@echo "lint-peers: sf_peer.c, run.sh, vtk_peer.py clean"
