#!/usr/bin/env bash
# deps.sh GROUP... — check that the tools and libraries a group of targets needs are
# present. Missing Debian packages are installed when running as root; otherwise the
# exact apt-get command is printed and the script fails.
#
# Groups: c (C model, renderer, tests; the volume layer's nifticlib and GDCM, and g++ for
# its one C++ file — every program links the volume layer; jansson for the fault layer's
# netlist reader), hdl (Verilator, Icarus), synth (Yosys, nextpnr-ice40, icestorm with the
# chip databases icetime reads), fuzz (clang + libFuzzer runtime), mpi (Open MPI), plot
# (gnuplot), waves (GTKWave: fst2vcd for VCD output, and the headless check of the save
# files under Xvfb), valgrind, install (help2man: the man pages from --help), cocotb
# (Debian's python3 with venv and pip, and Icarus, for the cocotb bench; the Python
# packages themselves go into build/venv, mk/cocotb.mk), peers (VTK, Xvfb, VolPack: make
# bench-peers), teem (libteem-dev and bzip2, for the evaluation of teem's NRRD reader only:
# make eval-teem, docs/volumes.md), asic-smoke (qflow's synthesis with the OSU 0.35 um
# library), asic (the whole standard-cell flow of syn/asic/: qflow and the tools it drives,
# both OSU libraries, KLayout under Xvfb for the layout picture).
set -euo pipefail

# check kind:probe:package — kind is cmd (on PATH), pc (pkg-config module), file, or deb
# (a Debian package installed: for libraries without a pkg-config module).
declare -A GROUP=(
  [c]="cmd:gcc:gcc cmd:g++:g++ cmd:make:make cmd:pkg-config:pkg-config pc:libpng:libpng-dev pc:zlib:zlib1g-dev pc:inih:libinih-dev pc:jansson:libjansson-dev deb:libnifti2-dev:libnifti2-dev deb:libgdcm-dev:libgdcm-dev"
  [hdl]="cmd:verilator:verilator cmd:iverilog:iverilog cmd:g++:g++"
  [synth]="cmd:yosys:yosys cmd:nextpnr-ice40:nextpnr-ice40 cmd:icepack:fpga-icestorm cmd:icetime:fpga-icestorm file:/usr/share/fpga-icestorm/chipdb/chipdb-8k.txt:fpga-icestorm-chipdb file:/usr/share/fpga-icestorm/chipdb/chipdb-5k.txt:fpga-icestorm-chipdb"
  [fuzz]="cmd:clang:clang file:/usr/lib/llvm-14/lib/clang/14.0.6/lib/linux/libclang_rt.fuzzer-x86_64.a:libclang-rt-14-dev"
  [mpi]="cmd:mpicc:libopenmpi-dev cmd:mpirun:openmpi-bin"
  [plot]="cmd:gnuplot:gnuplot-nox"
  [waves]="cmd:gtkwave:gtkwave cmd:fst2vcd:gtkwave cmd:xvfb-run:xvfb"
  [valgrind]="cmd:valgrind:valgrind"
  [install]="cmd:help2man:help2man cmd:install:coreutils"
  [teem]="deb:libteem-dev:libteem-dev cmd:bzip2:bzip2"
  [cocotb]="file:/usr/bin/python3:python3 file:/usr/lib/python3.11/ensurepip/__init__.py:python3-venv cmd:iverilog:iverilog cmd:gcc:gcc"
  [peers]="cmd:xvfb-run:xvfb cmd:xauth:xauth file:/usr/lib/python3/dist-packages/vtkmodules/__init__.py:python3-vtk9 file:/usr/include/volpack.h:libvolpack1-dev"
  [asic-smoke]="cmd:yosys:yosys cmd:tcsh:tcsh cmd:qflow:qflow file:/usr/lib/qflow/scripts/synthesize.sh:qflow file:/usr/lib/qflow/bin/blifFanout:qflow file:/usr/share/qflow/tech/osu035/osu035.sh:qflow-tech-osu035 file:/usr/share/qflow/tech/osu035/osu035_stdcells.lib:qflow-tech-osu035 file:/usr/share/qflow/tech/osu035/osu035_stdcells.v:qflow-tech-osu035"
  [asic]="cmd:yosys:yosys cmd:tcsh:tcsh cmd:qflow:qflow file:/usr/lib/qflow/bin/rc2dly:qflow file:/usr/lib/qflow/scripts/placement.sh:qflow cmd:graywolf:graywolf file:/usr/lib/graywolf/bin/TimberWolfSC:graywolf cmd:qrouter:qrouter file:/usr/lib/qrouter/qrouter.tcl:qrouter cmd:magic:magic cmd:netgen-lvs:netgen-lvs cmd:sta:opensta cmd:klayout:klayout cmd:xvfb-run:xvfb cmd:xauth:xauth file:/usr/share/qflow/tech/osu035/osu035.sh:qflow-tech-osu035 file:/usr/share/qflow/tech/osu035/osu035_stdcells.lib:qflow-tech-osu035 file:/usr/share/qflow/tech/osu035/osu035_stdcells.lef:qflow-tech-osu035 file:/usr/share/qflow/tech/osu035/osu035_stdcells.sp:qflow-tech-osu035 file:/usr/share/qflow/tech/osu035/SCN4M_SUBM.20.tech:qflow-tech-osu035 file:/usr/share/qflow/tech/osu035/osu035_setup.tcl:qflow-tech-osu035 file:/usr/share/qflow/tech/osu018/osu018.sh:qflow-tech-osu018 file:/usr/share/qflow/tech/osu018/osu018_stdcells.lib:qflow-tech-osu018 file:/usr/share/qflow/tech/osu018/osu018_stdcells.lef:qflow-tech-osu018 file:/usr/share/qflow/tech/osu018/osu018_stdcells.sp:qflow-tech-osu018 file:/usr/share/qflow/tech/osu018/SCN6M_SUBM.10.tech:qflow-tech-osu018 file:/usr/share/qflow/tech/osu018/osu018_setup.tcl:qflow-tech-osu018 file:/usr/share/qflow/tech/osu035/osu035_stdcells.v:qflow-tech-osu035 file:/usr/share/qflow/tech/osu018/osu018_stdcells.v:qflow-tech-osu018"
)

missing=()
for g in "$@"; do
  [[ -n "${GROUP[$g]+x}" ]] || { echo "deps.sh: unknown group '$g'" >&2; exit 2; }
  for item in ${GROUP[$g]}; do
    IFS=: read -r kind probe pkg <<<"$item"
    case $kind in
      cmd)  command -v "$probe" >/dev/null 2>&1 && continue ;;
      pc)   pkg-config --exists "$probe" 2>/dev/null && continue ;;
      file) [[ -e $probe ]] && continue ;;
      deb)  [[ $(dpkg-query -W -f='${Status}' "$probe" 2>/dev/null) == "install ok installed" ]] && continue ;;
    esac
    missing+=("$pkg")
  done
done
((${#missing[@]})) || exit 0

mapfile -t missing < <(printf '%s\n' "${missing[@]}" | sort -u)
cmd="apt-get install -y --no-install-recommends ${missing[*]}"
if [[ $(id -u) -eq 0 ]]; then
  echo "deps.sh: installing ${missing[*]}" >&2
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq >/dev/null
  apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
else
  echo "deps.sh: missing packages; run: sudo apt-get update && sudo $cmd" >&2
  exit 1
fi
