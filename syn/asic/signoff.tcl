# syn/asic/signoff.tcl — sign-off static timing of the routed chip (OpenSTA), run by
# sf_asic_flow.sh from the qflow project folder with SF_LIB set to the cell library.
#
# Netlist: synthesis/sf_comp.rtlnopwr.v (the netlist after placement's buffer-tree
# back-annotation, the one routed and checked by LVS). Parasitics: layout/sf_comp.spef,
# the RC trees qrouter extracted from the routed wires. The clock is propagated through
# its buffer tree, so skew and insertion delay are in every path.
#
# The report is printed with "@@ name" lines between sections; sf_asic_flow.sh splits it.

set lib $::env(SF_LIB)
read_liberty $lib
read_verilog synthesis/sf_comp.rtlnopwr.v
link_design sf_comp
read_sdc synthesis/sf_comp.sdc
# SF_SPEF: another SPEF of the same routing (the flow's capacitance what-if)
if {[info exists ::env(SF_SPEF)]} { read_spef $::env(SF_SPEF) } else { read_spef layout/sf_comp.spef }
set_propagated_clock [all_clocks]

set ins [delete_from_list [all_inputs] [get_ports clk]]

puts "@@ check_setup"
check_setup -verbose
puts "@@ annotation"
report_annotated_delay

puts "@@ worst_setup"
report_checks -path_delay max -fields {slew cap fanout input_pins nets} -digits 3
puts "@@ worst_hold"
report_checks -path_delay min -fields {slew cap fanout input_pins nets} -digits 3
puts "@@ worst_reg2reg"
report_checks -path_delay max -from [all_registers -clock_pins] -to [all_registers -data_pins] \
  -fields {slew cap fanout input_pins nets} -digits 3
puts "@@ endpoints_setup"
report_checks -path_delay max -group_count 100000 -endpoint_count 1 -format end -digits 3
puts "@@ worst_hold_reg2reg"
report_checks -path_delay min -from [all_registers -clock_pins] -to [all_registers -data_pins] \
  -fields {slew cap fanout input_pins nets} -digits 3
puts "@@ summary"
report_tns -digits 3

# Pin timing, per port group: the worst path from (or to) any port of the group.
# Inputs arrive at the clock edge (input delay 0), so an input's setup time at the pin is
# period - setup slack and its hold time is -(hold slack); outputs have output delay 0, so
# the arrival of the latest (earliest) path is the maximum (minimum) clock-to-out.
foreach g {rst s_axis_a_tdata s_axis_a_tvalid s_axis_a_tuser s_axis_a_tlast
           s_axis_b_tdata s_axis_b_tvalid s_axis_b_tuser s_axis_b_tlast m_axis_tready} {
  puts "@@ in_setup $g"
  report_checks -from [get_ports ${g}*] -path_delay max -format end -digits 3
  puts "@@ in_hold $g"
  report_checks -from [get_ports ${g}*] -path_delay min -format end -digits 3
}
foreach g {m_axis_tdata m_axis_tvalid m_axis_tuser m_axis_tlast s_axis_a_tready s_axis_b_tready
           stat_sat stat_sync_err stat_drop} {
  puts "@@ out_max $g"
  report_checks -to [get_ports ${g}*] -path_delay max -format end -digits 3
  puts "@@ out_min $g"
  report_checks -to [get_ports ${g}*] -path_delay min -format end -digits 3
}
# rst forces the readies and m_axis_tvalid low in the same cycle (a path through gates
# only, no flip-flop): its longest and shortest delay from the rst pin, unclocked.
puts "@@ rst_pd_max"
report_checks -path_delay max -from [get_ports rst] -to [get_ports {s_axis_a_tready s_axis_b_tready m_axis_tvalid}] \
  -unconstrained -format end -digits 3
puts "@@ rst_pd_min"
report_checks -path_delay min -from [get_ports rst] -to [get_ports {s_axis_a_tready s_axis_b_tready m_axis_tvalid}] \
  -unconstrained -format end -digits 3
# Clock insertion delay from the clk pin (rising edge) to the flip-flops: its spread is
# the skew of the buffered clock tree.
puts "@@ clock_latency_max"
report_checks -path_delay max -rise_from [get_ports clk] -to [all_registers -clock_pins] \
  -unconstrained -format end -digits 3
puts "@@ clock_latency_min"
report_checks -path_delay min -rise_from [get_ports clk] -to [all_registers -clock_pins] \
  -unconstrained -format end -digits 3
puts "@@ end"
exit
