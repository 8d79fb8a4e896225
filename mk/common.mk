# mk/common.mk — what every fragment shares: tools, flags, one static library per C
# layer (mk/layers.mk), the programs of app/, and the C-test rule.
#
# A layer L is compiled with -I for L and the layers it may use, and nothing else, so
# an include of a higher layer does not compile. build/lib/libsf_L.a is its library,
# build/lib-san/libsf_L.a the same under ASan and UBSan (every C test links those).
# app/NAME.c becomes build/bin/semiframe-NAME (and a -san twin for the tests).

BUILD    := build
BIN      := $(BUILD)/bin
CC       := gcc
VERSION  := $(shell cat VERSION)
CSTD     := -std=c11 -D_POSIX_C_SOURCE=200809L -D_DEFAULT_SOURCE -DSF_VERSION='"$(VERSION)"'
WARN     := -Wall -Wextra -Wshadow -Wstrict-prototypes -Wmissing-prototypes -Werror
OPT      := -O2 -g
PKGS     := libpng zlib inih jansson
# The flags below are read from pkg-config while make parses this file, so the C
# libraries must be there first: on a fresh machine this installs them (as root) or
# prints the apt-get line, before any flag is computed. A no-op when they are present.
DEPS_C_STATUS := $(shell scripts/deps.sh c 1>&2; echo $$?)
PKG_CFLAGS := $(shell pkg-config --cflags $(PKGS) 2>/dev/null)
PKG_LIBS   := $(shell pkg-config --libs $(PKGS) 2>/dev/null)
# Two libraries of the volume layer have no pkg-config module (Debian's libnifti2-dev
# and libgdcm-dev): nifticlib for NIfTI headers (C), GDCM for DICOM through the layer's
# one C++ file (volume/volume_dicom_gdcm.cpp), so every program links libstdc++ too.
NIFTI_CFLAGS := -isystem /usr/include/nifti
GDCM_CFLAGS  := $(patsubst %,-isystem %,$(firstword $(wildcard /usr/include/gdcm-*)))
PKG_CFLAGS += $(NIFTI_CFLAGS)
PKG_LIBS   += -lnifti2 -lznz -lgdcmMSFF -lgdcmDSED -lgdcmCommon -lstdc++
LDLIBS   := $(PKG_LIBS) -lm -pthread
# C++ (the GDCM shim only): the same warnings, the C++ standard GDCM's headers need.
CXX      := g++
CXXWARN  := -Wall -Wextra -Wshadow -Werror
# Sanitized flavour, for every C test in `make test`.
SAN      := -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer
CFLAGS     = $(CSTD) $(WARN) $(OPT) $(LAYER_INC) $(PKG_CFLAGS) -pthread
CFLAGS_SAN = $(CSTD) $(WARN) -O1 -g $(LAYER_INC) $(PKG_CFLAGS) -pthread $(SAN)
CXXFLAGS     = -std=c++14 $(CXXWARN) $(OPT) $(LAYER_INC) $(GDCM_CFLAGS) -pthread
CXXFLAGS_SAN = -std=c++14 $(CXXWARN) -O1 -g $(LAYER_INC) $(GDCM_CFLAGS) -pthread $(SAN)
# Every object's header dependencies, read back below.
DEPFLAGS   := -MMD -MP

# The include path of a folder: itself and the layers it may use.
layer_inc = $(foreach d,$(1) $(LAYER_DEPS_$(1)),-I$(d))
# All layers' include path (the test programs and fuzz targets).
ALL_INC := $(foreach d,$(LAYERS) tb,-I$(d))
$(foreach d,$(LAYERS) app tb mpi tests,\
  $(eval $(BUILD)/obj/$(d)/%.o $(BUILD)/obj-san/$(d)/%.o: LAYER_INC := $(call layer_inc,$(d))))

$(BUILD)/obj/%.o: %.c | deps-c
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS) $(DEPFLAGS) -c $< -o $@
$(BUILD)/obj-san/%.o: %.c | deps-c
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS_SAN) $(DEPFLAGS) -c $< -o $@
$(BUILD)/obj/%.o: %.cpp | deps-c
	@mkdir -p $(dir $@)
	$(CXX) $(CXXFLAGS) $(DEPFLAGS) -c $< -o $@
$(BUILD)/obj-san/%.o: %.cpp | deps-c
	@mkdir -p $(dir $@)
	$(CXX) $(CXXFLAGS_SAN) $(DEPFLAGS) -c $< -o $@

# One library per layer: its C files (and, in volume/, the one C++ shim over GDCM).
layer_srcs = $(wildcard $(1)/*.c $(1)/*.cpp)
src_objs = $(patsubst %.cpp,$(1)/%.o,$(patsubst %.c,$(1)/%.o,$(2)))
define LAYER_LIB
$(BUILD)/lib/libsf_$(1).a: $(call src_objs,$(BUILD)/obj,$(call layer_srcs,$(1)))
	@mkdir -p $$(dir $$@)
	rm -f $$@ && ar rcs $$@ $$^
$(BUILD)/lib-san/libsf_$(1).a: $(call src_objs,$(BUILD)/obj-san,$(call layer_srcs,$(1)))
	@mkdir -p $$(dir $$@)
	rm -f $$@ && ar rcs $$@ $$^
endef
$(foreach l,$(LAYERS),$(eval $(call LAYER_LIB,$(l))))
# Link order: higher layers first.
LAYERS_REV := $(shell echo $(LAYERS) | tr ' ' '\n' | tac)
# libs L...: the archives of layers L and everything below them, in link order.
LIBS     := $(foreach l,$(LAYERS_REV),$(BUILD)/lib/libsf_$(l).a)
LIBS_SAN := $(foreach l,$(LAYERS_REV),$(BUILD)/lib-san/libsf_$(l).a)
libs_of     = $(foreach l,$(LAYERS_REV),$(if $(filter $(l),$(1) $(foreach m,$(1),$(LAYER_DEPS_$(m)))),$(BUILD)/lib/libsf_$(l).a))
libs_san_of = $(foreach l,$(LAYERS_REV),$(if $(filter $(l),$(1) $(foreach m,$(1),$(LAYER_DEPS_$(m)))),$(BUILD)/lib-san/libsf_$(l).a))

# The version is one file (VERSION, compiled in through CSTD); what prints it depends on it.
$(BUILD)/obj/util/sf_version.o $(BUILD)/obj-san/util/sf_version.o: VERSION

# Programs: app/NAME.c -> build/bin/semiframe-NAME (plus a -san twin for tests).
APP_SRCS  := $(filter-out app/semiframe.c,$(wildcard app/*.c))
APP_NAMES := $(patsubst app/%.c,%,$(APP_SRCS))
PROGS     := $(APP_NAMES:%=$(BIN)/semiframe-%)
PROGS_SAN := $(PROGS:%=%-san)
$(BIN)/semiframe-%: $(BUILD)/obj/app/%.o $(LIBS)
	@mkdir -p $(BIN)
	$(CC) $(CFLAGS) -o $@ $^ $(LDLIBS)
$(BIN)/semiframe-%-san: $(BUILD)/obj-san/app/%.o $(LIBS_SAN)
	@mkdir -p $(BIN)
	$(CC) $(CFLAGS_SAN) -o $@ $^ $(LDLIBS)

.PHONY: progs
progs: $(PROGS) $(BIN)/semiframe

# `semiframe CMD ...` runs build/bin/semiframe-CMD (git-style dispatch, app/semiframe.c).
$(BIN)/semiframe: $(BUILD)/obj/app/semiframe.o $(call libs_of,util)
	@mkdir -p $(BIN)
	$(CC) $(CFLAGS) -o $@ $^ $(LDLIBS)

# A C test: tests/NAME.c -> build/tests/NAME, sanitized, linked with every layer.
$(BUILD)/tests/%: $(BUILD)/obj-san/tests/%.o $(LIBS_SAN) | deps-c
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS_SAN) -o $@ $^ $(LDLIBS)
$(BUILD)/obj-san/tests/%.o: LAYER_INC := $(ALL_INC) -Itests
$(BUILD)/obj/tests/%.o: LAYER_INC := $(ALL_INC) -Itests

-include $(shell find $(BUILD)/obj $(BUILD)/obj-san -name '*.d' 2>/dev/null)

# Tool groups checked by scripts/deps.sh (name:package pairs live there).
.PHONY: deps-c deps-hdl
deps-c:
	@scripts/deps.sh c
deps-hdl:
	@scripts/deps.sh hdl

DEPS_ALL := c hdl synth fuzz mpi plot waves valgrind install cocotb teem

# Verilator: one thin C++ main over C; the C library is linked in as an archive.
VERILATOR   := verilator
VFLAGS      := -Wall --assert -Irtl
VERILATOR_CFLAGS := -O1 -std=c++14
IVERILOG    := iverilog -g2005 -Wall

# The read-only sample volumes laid beside the clone (never copied into the repo).
SHARED_DATA ?= ../shared/data

# A C test that links only some layers (so that a file that does not build in a higher
# layer cannot stop a lower layer's tests): $(call C_TEST,NAME,LAYER...).
define C_TEST
$(BUILD)/tests/$(1): $(BUILD)/obj-san/tests/$(1).o $(call libs_san_of,$(2)) | deps-c
	@mkdir -p $$(dir $$@)
	$$(CC) $$(CFLAGS_SAN) -o $$@ $$^ $$(LDLIBS)
endef
