# mk/layers.mk — the C layers, bottom first, and what each may include (the one table:
# the build gives each layer only these include directories, and tests/test_layers.sh
# checks every #include against it).
#
#   util      errors, files, clocks, option parsing, the check reporter
#   cmodel    the chip's arithmetic, frames, k-d hierarchy, tree, background composite
#   vectors   test-vector sets of the chip and of trees: reader, writer, scenarios
#   fault     gate-level netlists, stuck-at faults and their simulation over vector sets
#   volume    volume files in (NRRD, MetaImage, VTK, raw, NIfTI, DICOM) and out, synthetic volumes
#   renderer  the ray caster: blocks, cameras, transfer functions, quantization
#   scene     scene files and the one pipeline every program runs, its outputs
#   study     measurements over the pipeline: the speed-for-accuracy study, the renderer benchmark
#
# Beside the layers (programs and benches, not libraries): app (one file per program),
# tb (bench logic), mpi (the MPI program), tests (may include anything).
LAYERS := util cmodel vectors fault volume renderer scene study

LAYER_DEPS_util     :=
LAYER_DEPS_cmodel   := util
LAYER_DEPS_vectors  := util cmodel
LAYER_DEPS_fault    := util cmodel vectors
LAYER_DEPS_volume   := util
LAYER_DEPS_renderer := util cmodel volume
LAYER_DEPS_scene    := util cmodel vectors volume renderer
LAYER_DEPS_study    := util cmodel vectors volume renderer scene
LAYER_DEPS_app      := util cmodel vectors fault volume renderer scene study
LAYER_DEPS_tb       := util cmodel vectors
LAYER_DEPS_mpi      := util cmodel vectors volume renderer scene
LAYER_DEPS_tests    := util cmodel vectors fault volume renderer scene study tb
