# gtkw_traces.tcl — run by GTKWave (gtkwave -S) on a dump and its save file: prints
# one line "trace NAME" per trace GTKWave resolved and displays (group labels
# included), "window T0 T1" (the time span on screen), and, when the environment
# variable SF_GRAB names a file, grabs the main window to that PNG; then quits.
# scripts/gtkw_check.sh compares the list with the save file.
set n [gtkwave::getTotalNumTraces]
for {set i 0} {$i < $n} {incr i} {
    puts "trace [gtkwave::getTraceNameFromIndex $i]"
}
puts "window [gtkwave::getWindowStartTime] [gtkwave::getWindowEndTime]"
if {[info exists env(SF_GRAB)] && $env(SF_GRAB) ne ""} {
    gtkwave::/File/Grab_To_File $env(SF_GRAB)
}
gtkwave::/File/Quit
