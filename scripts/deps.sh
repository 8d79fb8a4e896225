#!/usr/bin/env bash
# deps.sh GROUP... — check that the tools and libraries a group of targets needs are
# present. Missing Debian packages are installed when running as root; otherwise the
# exact apt-get command is printed and the script fails.
#
# Groups: c (C model, renderer, tests; the volume layer's nifticlib and GDCM, and g++ for
# its one C++ file — every program links the volume layer), hdl (Verilator, Icarus), synth (Yosys,
# nextpnr-ice40, icestorm), fuzz (clang + libFuzzer runtime), mpi (Open MPI),
# plot (gnuplot), waves (GTKWave: fst2vcd for VCD output, and the headless check of the
# save files under Xvfb), valgrind, install (help2man: the man pages from --help),
# cocotb (Debian's python3 with venv and pip, and Icarus, for the cocotb bench; the Python
# packages themselves go into build/venv, mk/cocotb.mk), teem (libteem-dev and bzip2, for
# the evaluation of teem's NRRD reader only: make eval-teem, docs/volumes.md).
set -euo pipefail

# check kind:probe:package — kind is cmd (on PATH), pc (pkg-config module), file, or deb
# (a Debian package installed: for libraries without a pkg-config module).
declare -A GROUP=(
  [c]="cmd:gcc:gcc cmd:g++:g++ cmd:make:make cmd:pkg-config:pkg-config pc:libpng:libpng-dev pc:zlib:zlib1g-dev pc:inih:libinih-dev deb:libnifti2-dev:libnifti2-dev deb:libgdcm-dev:libgdcm-dev"
  [hdl]="cmd:verilator:verilator cmd:iverilog:iverilog cmd:g++:g++"
  [synth]="cmd:yosys:yosys cmd:nextpnr-ice40:nextpnr-ice40 cmd:icepack:fpga-icestorm"
  [fuzz]="cmd:clang:clang file:/usr/lib/llvm-14/lib/clang/14.0.6/lib/linux/libclang_rt.fuzzer-x86_64.a:libclang-rt-14-dev"
  [mpi]="cmd:mpicc:libopenmpi-dev cmd:mpirun:openmpi-bin"
  [plot]="cmd:gnuplot:gnuplot-nox"
  [waves]="cmd:gtkwave:gtkwave cmd:fst2vcd:gtkwave cmd:xvfb-run:xvfb"
  [valgrind]="cmd:valgrind:valgrind"
  [install]="cmd:help2man:help2man cmd:install:coreutils"
  [teem]="deb:libteem-dev:libteem-dev cmd:bzip2:bzip2"
  [cocotb]="file:/usr/bin/python3:python3 file:/usr/lib/python3.11/ensurepip/__init__.py:python3-venv cmd:iverilog:iverilog cmd:gcc:gcc"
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
