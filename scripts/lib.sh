# scripts/lib.sh — what the project's shell tests and bench scripts share: the report
# lines tests/run_all.sh counts, the chip's RTL file list, the chip's defaults.
# Source it: . "$(dirname "$0")/../scripts/lib.sh" (or the path from the source tree).
#
#   pass NAME MESSAGE     prints "PASS NAME: MESSAGE" (NAME after $SF_TEST_PREFIX)
#   fail NAME MESSAGE     prints "FAIL NAME: MESSAGE" and counts it in $fails
#   check NAME STATUS MSG pass when STATUS is 0, else fail
#   finish                exit 1 when anything failed, else 0
#   rtl_files LIST        the files of rtl/LIST (sf_comp.files, checkers.files), one a line,
#                         with their rtl/ path
#   chip_default KEY      the chip's default W or round, from the built-in scene (the one
#                         source: cmodel/sf_arith.h through semiframe render --print-scene)

SF_ROOT=${SF_ROOT:-$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)}
BUILD=${BUILD:-build}
BIN=${BIN:-$BUILD/bin}
fails=${fails:-0}

pass() { echo "PASS ${SF_TEST_PREFIX:-}$1${2:+: $2}"; }
fail() { echo "FAIL ${SF_TEST_PREFIX:-}$1${2:+: $2}"; fails=$((fails + 1)); }
check() { if [[ $2 == 0 ]]; then pass "$1" "${3:-}"; else fail "$1" "${3:-}"; fi; }
finish() { ((fails == 0)); exit $?; }

rtl_files() { sed -e '/^#/d' -e '/^$/d' -e "s|^|$SF_ROOT/rtl/|" "$SF_ROOT/rtl/$1"; }

chip_default() {
  "$BIN/semiframe-render" --default --print-scene | sed -n "s/^$1 = //p"
}
