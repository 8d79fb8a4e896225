# mk/scene.mk — the scene layer (scene/: scene files, the pipeline, its outputs): its
# tests (docs/sim.md).

SCENE_TESTS := test_scene test_sim_metrics test_png test_pictures
$(foreach t,$(SCENE_TESTS),$(eval $(call C_TEST,$(t),scene)))

.PHONY: test-scene test-sim-metrics
TESTS += test-scene test-sim-metrics
test-scene: $(BUILD)/tests/test_scene $(BUILD)/tests/test_png $(BUILD)/tests/test_pictures $(BIN)/semiframe-render \
	  $(BIN)/semiframe-volume_info $(BIN)/semiframe-stream
	@rc=0; for t in $(BUILD)/tests/test_scene $(BUILD)/tests/test_png; do $$t || rc=1; done; \
	$(BUILD)/tests/test_pictures $(BIN) || rc=1; \
	BIN=$(BIN) tests/test_scene_keys.sh || rc=1; BIN=$(BIN) tests/test_volume_formats.sh || rc=1; exit $$rc
test-sim-metrics: $(BUILD)/tests/test_sim_metrics
	@$<
HELP_LINES += "make test-scene              scene files: every key, defaults, errors, round trip; the docs' key table; PNG writer; NIfTI/DICOM render as NRRD"
