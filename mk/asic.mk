# mk/asic.mk — the chip through a standard-cell flow (qflow on the OSU 0.35 um and
# 0.18 um libraries): synthesis to GDS, sign-off STA, DRC, LVS -> docs/asic.md.
#
#   make asic             both technologies, one after the other (about an hour each on
#                         one core), then docs/asic.md and docs/img/asic-*.png; prints
#                         its run time
#   make asic-osu035      one technology's flow (build/asic/osu035/, result.txt)
#   make test-asic-smoke  the fast check in `make test`: qflow synthesis on OSU 0.35 um,
#                         the netlist's ports, cells and latches, with negative controls
#   make asic-gates       every chip vector set of `make vectors` replayed four-state on
#                         the synthesized and the routed netlist of both libraries, the RTL
#                         beside each in lockstep, canaries; the tree sets with every chip
#                         a synthesized OSU 0.35 um netlist -> build/asic/gates.txt
#   make test-asic-gates  the fast gate-level check in `make test`: 400 cycles on the
#                         synthesized OSU 0.35 um netlist, lockstep, canaries, the reset rule
#
# The qflow project folders are generated under build/asic/ from the committed
# configuration in syn/asic/ (sf_asic_flow.sh says how).

ASIC_OUT   := $(BUILD)/asic
ASIC_TECHS := osu035 osu018
# the flow's own files (not its tests, the report or the gate-level replays)
ASIC_DEPS  := $(CHIP_RTL) $(filter-out syn/asic/test_%.sh syn/asic/asic_report.sh syn/asic/gate_%.sh syn/asic/vec_head.sh,$(wildcard syn/asic/*))

.PHONY: asic deps-asic deps-asic-smoke test-asic-smoke $(ASIC_TECHS:%=asic-%)
deps-asic:
	@scripts/deps.sh asic
deps-asic-smoke:
	@scripts/deps.sh asic-smoke
DEPS_ALL += asic

# qrouter's RC trees -> SPEF for the sign-off STA (a C program of the flow)
ASIC_RC2SPEF := $(ASIC_OUT)/rc2spef
$(ASIC_RC2SPEF): syn/asic/rc2spef.c | deps-c
	@mkdir -p $(dir $@)
	$(CC) $(CSTD) $(WARN) -Wconversion -Wno-sign-conversion -O2 -o $@ $<

# One flow at a time (the machine's cores are shared): each technology waits for the one
# before it. The stamp is written only when every stage passed.
$(ASIC_OUT)/osu035.done: $(ASIC_DEPS) $(ASIC_RC2SPEF) | deps-asic
	SF_RC2SPEF=$(ASIC_RC2SPEF) syn/asic/sf_asic_flow.sh osu035 $(ASIC_OUT)/osu035
	@touch $@
$(ASIC_OUT)/osu018.done: $(ASIC_DEPS) $(ASIC_RC2SPEF) | deps-asic $(ASIC_OUT)/osu035.done
	SF_RC2SPEF=$(ASIC_RC2SPEF) syn/asic/sf_asic_flow.sh osu018 $(ASIC_OUT)/osu018
	@touch $@
$(ASIC_TECHS:%=asic-%): asic-%: $(ASIC_OUT)/%.done

# Gate-level replays of the vector sets on the flows' netlists (5-15 minutes
# a netlist here). prod_w16r1 holds every chip set line for line (chip_w16r1, scene_default,
# then the stuck-at top-up), and is replayed with the RTL beside the netlist (lockstep:
# the RTL against exp.hex, the gates against the RTL on every output of every cycle, X
# included), so every set's every compared bit is checked on the gates; the gates alone
# (+xcheck) and the canaries run on the first 1000 cycles of chip_w16r1. gates.txt: the
# PASS/FAIL lines, the run times and the md5 of each netlist replayed (to tell which run
# of the flow they replayed).
ASIC_GATE_HEAD := $(ASIC_OUT)/gates/chip_w16r1_head1000
$(ASIC_GATE_HEAD)/meta.txt: syn/asic/vec_head.sh | $(VEC_OUT)/prod_w16r1
	syn/asic/vec_head.sh $(VEC_OUT)/chip_w16r1 $(ASIC_GATE_HEAD) 1000
$(VEC_OUT)/prod_w16r1:
	$(MAKE) --no-print-directory vectors
ASIC_GATE_RUNS := $(foreach t,$(ASIC_TECHS),$(t)-synth $(t)-routed)
$(ASIC_OUT)/gates/%.txt: $(ASIC_TECHS:%=$(ASIC_OUT)/%.done) $(ASIC_GATE_HEAD)/meta.txt syn/asic/gate_sim.sh tb/icarus/replay_tb.v | deps-asic deps-hdl
	@t=$(firstword $(subst -, ,$*)); k=$(lastword $(subst -, ,$*)); \
	  net=$(ASIC_OUT)/$$t/synthesis/sf_comp$$( [ $$k = synth ] && echo _synth).rtlnopwr.v; \
	  mkdir -p $(dir $@); t0=$$(date +%s); \
	  syn/asic/gate_sim.sh $$t $$net $(ASIC_OUT)/gates/$* $* --lockstep $(VEC_OUT)/prod_w16r1 --canaries \
	    $(ASIC_GATE_HEAD) >$@.tmp 2>$@.err; st=$$?; \
	  echo "netlist $$net $$(md5sum <$$net | cut -c1-32)" >>$@.tmp; \
	  echo "time_s $$(( $$(date +%s) - t0 ))" >>$@.tmp; cat $@.tmp; mv $@.tmp $@; exit $$st
$(ASIC_OUT)/gates/tree-osu035.txt: $(ASIC_OUT)/osu035.done syn/asic/gate_tree.sh tb/icarus/replay_tb.v | deps-asic deps-hdl $(VEC_OUT)/prod_w16r1
	@mkdir -p $(dir $@); t0=$$(date +%s); net=$(ASIC_OUT)/osu035/synthesis/sf_comp_synth.rtlnopwr.v; \
	  syn/asic/gate_tree.sh osu035 $(ASIC_OUT)/gates/tree-osu035 $$net $(VEC_OUT)/tree_3x1x1 \
	    $(VEC_OUT)/tree_2x2x2_culled >$@.tmp 2>$@.err; st=$$?; \
	  echo "netlist $$net $$(md5sum <$$net | cut -c1-32)" >>$@.tmp; \
	  echo "time_s $$(( $$(date +%s) - t0 ))" >>$@.tmp; cat $@.tmp; mv $@.tmp $@; exit $$st
ASIC_GATE_TXT := $(ASIC_GATE_RUNS:%=$(ASIC_OUT)/gates/%.txt) $(ASIC_OUT)/gates/tree-osu035.txt
.PHONY: asic-gates
asic-gates: | deps-asic
	@t0=$$(date +%s); \
	  $(MAKE) --no-print-directory -j2 $(ASIC_GATE_TXT); st=$$?; \
	  cat $(ASIC_GATE_TXT) 2>/dev/null | grep -E '^(PASS|FAIL)' >$(ASIC_OUT)/gates.txt; \
	  cat $(ASIC_GATE_TXT) 2>/dev/null | grep -E '^(netlist|time_s) ' >>$(ASIC_OUT)/gates.txt; \
	  echo "make asic-gates: $$(grep -c '^PASS' $(ASIC_OUT)/gates.txt) PASS, $$(grep -c '^FAIL' $(ASIC_OUT)/gates.txt) FAIL in $$(( $$(date +%s) - t0 )) s"; \
	  exit $$st

docs/asic.md: $(ASIC_TECHS:%=$(ASIC_OUT)/%.done) syn/asic/asic_report.sh
	syn/asic/asic_report.sh $(ASIC_OUT) $@

asic: | deps-asic
	@t0=$$(date +%s); $(MAKE) --no-print-directory docs/asic.md \
	  && echo "make asic: done in $$(( $$(date +%s) - t0 )) s"

TESTS += test-asic-smoke
test-asic-smoke: | deps-asic-smoke
	@syn/asic/test_asic_smoke.sh

TESTS += test-asic-gates
test-asic-gates: $(CHIP_VECGEN) | deps-asic-smoke deps-hdl
	@syn/asic/test_asic_gates.sh $(CHIP_VECGEN)

HELP_LINES += "make asic                    qflow standard-cell flow on OSU 0.35/0.18 um: GDS, sign-off STA, DRC, LVS -> docs/asic.md (~2 h)"
HELP_LINES += "make asic-gates              every chip vector set replayed four-state on the synthesized and routed netlists (+ lockstep with the RTL, canaries)"
HELP_LINES += "make test-asic-gates         400 cycles on the synthesized OSU 0.35 um netlist: replay, lockstep, canaries, the reset rule"
HELP_LINES += "make test-asic-smoke         qflow synthesis on OSU 0.35 um: ports, cells, no latch (+ negative controls)"
