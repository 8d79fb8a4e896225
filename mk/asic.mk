# mk/asic.mk — the chip through a standard-cell flow (qflow on the OSU 0.35 um and
# 0.18 um libraries): synthesis to GDS, sign-off STA, DRC, LVS -> docs/asic.md.
#
#   make asic             both technologies, one after the other (about an hour each on
#                         one core), then docs/asic.md and docs/img/asic-*.png; prints
#                         its run time
#   make asic-osu035      one technology's flow (build/asic/osu035/, result.txt)
#   make test-asic-smoke  the fast check in `make test`: qflow synthesis on OSU 0.35 um,
#                         the netlist's ports, cells and latches, with negative controls
#
# The qflow project folders are generated under build/asic/ from the committed
# configuration in syn/asic/ (sf_asic_flow.sh says how).

ASIC_OUT   := $(BUILD)/asic
ASIC_TECHS := osu035 osu018
ASIC_DEPS  := $(CHIP_RTL) $(filter-out syn/asic/test_asic_smoke.sh syn/asic/asic_report.sh,$(wildcard syn/asic/*))

.PHONY: asic deps-asic deps-asic-smoke test-asic-smoke $(ASIC_TECHS:%=asic-%)
deps-asic:
	@scripts/deps.sh asic
deps-asic-smoke:
	@scripts/deps.sh asic-smoke
DEPS_ALL += asic

# One flow at a time (the machine's cores are shared): each technology waits for the one
# before it. The stamp is written only when every stage passed.
$(ASIC_OUT)/osu035.done: $(ASIC_DEPS) | deps-asic
	syn/asic/sf_asic_flow.sh osu035 $(ASIC_OUT)/osu035
	@touch $@
$(ASIC_OUT)/osu018.done: $(ASIC_DEPS) | deps-asic $(ASIC_OUT)/osu035.done
	syn/asic/sf_asic_flow.sh osu018 $(ASIC_OUT)/osu018
	@touch $@
$(ASIC_TECHS:%=asic-%): asic-%: $(ASIC_OUT)/%.done

docs/asic.md: $(ASIC_TECHS:%=$(ASIC_OUT)/%.done) syn/asic/asic_report.sh
	syn/asic/asic_report.sh $(ASIC_OUT) $@

asic: | deps-asic
	@t0=$$(date +%s); $(MAKE) --no-print-directory docs/asic.md \
	  && echo "make asic: done in $$(( $$(date +%s) - t0 )) s"

TESTS += test-asic-smoke
test-asic-smoke: | deps-asic-smoke
	@syn/asic/test_asic_smoke.sh

HELP_LINES += "make asic                    qflow standard-cell flow on OSU 0.35/0.18 um: GDS, sign-off STA, DRC, LVS -> docs/asic.md (~2 h)"
HELP_LINES += "make test-asic-smoke         qflow synthesis on OSU 0.35 um: ports, cells, no latch (+ negative controls)"
