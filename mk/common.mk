# Shared build settings: compilers, flags, the C library every program links.
# Library sources are every .c in cmodel/ and renderer/ except *_main.c,
# which are programs: renderer/render_main.c becomes build/bin/semiframe-render.

BUILD    := build
BIN      := $(BUILD)/bin
CC       := gcc
CSTD     := -std=c11 -D_POSIX_C_SOURCE=200809L -D_DEFAULT_SOURCE
WARN     := -Wall -Wextra -Wshadow -Wstrict-prototypes -Wmissing-prototypes -Werror
OPT      := -O2 -g
PKGS     := libpng zlib inih
# The flags below are read from pkg-config while make parses this file, so the C
# libraries must be there first: on a fresh machine this installs them (as root) or
# prints the apt-get line, before any flag is computed. A no-op when they are present.
DEPS_C_STATUS := $(shell scripts/deps.sh c 1>&2; echo $$?)
PKG_CFLAGS := $(shell pkg-config --cflags $(PKGS) 2>/dev/null)
PKG_LIBS   := $(shell pkg-config --libs $(PKGS) 2>/dev/null)
INCLUDES := -Icmodel -Irenderer
CFLAGS   := $(CSTD) $(WARN) $(OPT) $(INCLUDES) $(PKG_CFLAGS) -pthread
LDLIBS   := $(PKG_LIBS) -lm -pthread
# Sanitized flavour, for every C test in `make test`.
SAN      := -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer
CFLAGS_SAN := $(CSTD) $(WARN) -O1 -g $(INCLUDES) $(PKG_CFLAGS) -pthread $(SAN)

LIB_SRCS := $(filter-out %_main.c,$(wildcard cmodel/*.c renderer/*.c))
PROG_SRCS := $(wildcard cmodel/*_main.c renderer/*_main.c)
LIB      := $(BUILD)/libsf.a
LIB_SAN  := $(BUILD)/libsf-san.a
LIB_OBJS := $(LIB_SRCS:%.c=$(BUILD)/obj/%.o)
LIB_OBJS_SAN := $(LIB_SRCS:%.c=$(BUILD)/obj-san/%.o)
HDRS     := $(wildcard cmodel/*.h renderer/*.h tests/*.h)

# Programs: <dir>/<name>_main.c -> build/bin/semiframe-<name> (plus a -san twin for tests).
PROGS     := $(foreach s,$(PROG_SRCS),$(BIN)/semiframe-$(patsubst %_main.c,%,$(notdir $(s))))
PROGS_SAN := $(PROGS:%=%-san)

$(BUILD)/obj/%.o: %.c $(HDRS) | deps-c
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS) -c $< -o $@
$(BUILD)/obj-san/%.o: %.c $(HDRS) | deps-c
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS_SAN) -c $< -o $@
$(LIB): $(LIB_OBJS)
	@mkdir -p $(dir $@)
	rm -f $@ && ar rcs $@ $^
$(LIB_SAN): $(LIB_OBJS_SAN)
	@mkdir -p $(dir $@)
	rm -f $@ && ar rcs $@ $^

define PROG_RULE
$(BIN)/semiframe-$(patsubst %_main.c,%,$(notdir $(1))): $(BUILD)/obj/$(1:.c=.o) $(LIB)
	@mkdir -p $(BIN)
	$(CC) $(CFLAGS) -o $$@ $$^ $(LDLIBS)
$(BIN)/semiframe-$(patsubst %_main.c,%,$(notdir $(1)))-san: $(BUILD)/obj-san/$(1:.c=.o) $(LIB_SAN)
	@mkdir -p $(BIN)
	$(CC) $(CFLAGS_SAN) -o $$@ $$^ $(LDLIBS)
endef
$(foreach s,$(PROG_SRCS),$(eval $(call PROG_RULE,$(s))))

.PHONY: progs
progs: $(PROGS) $(BIN)/semiframe

# `semiframe CMD ...` runs build/bin/semiframe-CMD (git-style dispatch).
$(BIN)/semiframe: scripts/semiframe
	@mkdir -p $(BIN)
	cp $< $@ && chmod +x $@

# A C test: tests/test_<name>.c -> build/tests/test_<name>, sanitized, linked with libsf-san.
$(BUILD)/tests/%: tests/%.c $(LIB_SAN) $(HDRS) | deps-c
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS_SAN) -Itests -o $@ $< $(LIB_SAN) $(LDLIBS)

# Tool groups checked by scripts/deps.sh (name:package pairs live there).
.PHONY: deps-c deps-hdl
deps-c:
	@scripts/deps.sh c
deps-hdl:
	@scripts/deps.sh hdl

DEPS_ALL := c hdl synth fuzz mpi plot

# Verilator: one thin C++ main over C; the C library is linked in as an archive.
VERILATOR   := verilator
VFLAGS      := -Wall --assert -Irtl
VERILATOR_CFLAGS := -O1 -std=c++14
IVERILOG    := iverilog -g2005 -Wall

# The read-only sample volumes laid beside the clone (never copied into the repo).
SHARED_DATA ?= ../shared/data
