# mk/install.mk — `make install`: the tool, relocatable (docs/install.md).
#
# make install [PREFIX=/usr/local] [DESTDIR=...]:
#   PREFIX/bin/semiframe                    the dispatcher
#   PREFIX/libexec/semiframe/semiframe-*    the programs
#   PREFIX/share/semiframe/                 what `semiframe sim` needs at run time: rtl/,
#                                           the tree harness (tb/), its C archives (lib/),
#                                           the scenes and the sample volumes they read (data/)
#   PREFIX/share/man/man1/semiframe*.1      man pages, from each program's --help (help2man)
PREFIX ?= /usr/local
DESTDIR ?=
INSTALL_PROGS := $(filter-out %/semiframe-benchrender,$(PROGS))
SHARE_DIR = $(DESTDIR)$(PREFIX)/share/semiframe
MAN_DIR = $(DESTDIR)$(PREFIX)/share/man/man1
TB_RUNTIME := tb/tree_build.sh tb/tree_main.cpp tb/tree_tb.h tb/tree_sim.vlt
.PHONY: install uninstall deps-install man
deps-install:
	@scripts/deps.sh install
# The man pages, from the programs' own --help and --version.
MAN_PAGES := $(BUILD)/man/semiframe.1 $(INSTALL_PROGS:$(BIN)/%=$(BUILD)/man/%.1)
$(BUILD)/man/semiframe.1: $(BIN)/semiframe | deps-install
	@mkdir -p $(dir $@)
	help2man --no-info --version-string "$(VERSION)" --name "the compositing chip of hierarchically composited ray-cast volume rendering, its C model and its ray caster" -o $@ $<
$(BUILD)/man/semiframe-%.1: $(BIN)/semiframe-% | deps-install
	@mkdir -p $(dir $@)
	help2man --no-info --version-string "$(VERSION)" --name "$$($< --help | sed -n 2p | sed 's/[.:]$$//')" -o $@ $<
man: $(MAN_PAGES)
install: $(INSTALL_PROGS) $(BIN)/semiframe $(TREE_DIR)/libtree-test.a $(TREE_DIR)/libtree-fast.a $(MAN_PAGES)
	install -d $(DESTDIR)$(PREFIX)/bin $(DESTDIR)$(PREFIX)/libexec/semiframe $(SHARE_DIR)/rtl $(SHARE_DIR)/tb \
	  $(SHARE_DIR)/lib $(SHARE_DIR)/scenes $(SHARE_DIR)/data $(MAN_DIR)
	install -m 755 $(BIN)/semiframe $(DESTDIR)$(PREFIX)/bin/semiframe
	install -m 755 $(INSTALL_PROGS) $(DESTDIR)$(PREFIX)/libexec/semiframe/
	install -m 644 $(RTL_SRCS) rtl/sf_comp.files rtl/checkers.files $(SHARE_DIR)/rtl/
	install -m 644 $(filter-out %.sh,$(TB_RUNTIME)) $(SHARE_DIR)/tb/
	install -m 755 tb/tree_build.sh $(SHARE_DIR)/tb/
	install -m 644 $(TREE_DIR)/libtree-test.a $(TREE_DIR)/libtree-fast.a $(SHARE_DIR)/lib/
	install -m 644 scenes/*.ini $(SHARE_DIR)/scenes/
	install -m 644 data/*.nrrd data/README.md data/vtk-data-LICENSE.txt data/vtk-data-Copyright.txt $(SHARE_DIR)/data/
	install -m 644 $(MAN_PAGES) $(MAN_DIR)/
	@echo "installed semiframe $(VERSION) under $(DESTDIR)$(PREFIX)"
uninstall:
	rm -rf $(DESTDIR)$(PREFIX)/libexec/semiframe $(SHARE_DIR) $(DESTDIR)$(PREFIX)/bin/semiframe \
	  $(MAN_DIR)/semiframe.1 $(MAN_DIR)/semiframe-*.1
HELP_LINES += "make install [PREFIX=/usr/local] [DESTDIR=]  the tool, its run-time files and man pages"

TESTS += test-install
.PHONY: test-install
test-install: | deps-install deps-hdl
	@tests/test_install.sh
HELP_LINES += "make test-install       make install into a temporary root; semiframe sim from an unrelated directory"
