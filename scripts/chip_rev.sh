#!/usr/bin/env bash
# chip_rev.sh [RTL_DIR] — the revision of the chip a report measures: the last commit that
# touched the chip's sources (RTL_DIR/sf_comp.files and the files it lists; default rtl),
# with "+" when the working tree differs from it there; "unknown" outside a git checkout.
# Every generated report records it (syn/sf_synth.sh, formal/run_formal.sh, the standard-
# cell flow), and tests/test_reports.sh compares it with the sources' current one.
set -uo pipefail
rtl=${1:-rtl}
[[ -f $rtl/sf_comp.files ]] || { echo "chip_rev.sh: $rtl/sf_comp.files: missing" >&2; exit 2; }
mapfile -t files < <(sed -e '/^#/d' -e '/^$/d' -e "s|^|$rtl/|" "$rtl/sf_comp.files")
files+=("$rtl/sf_comp.files")
rev=$(git log -1 --format=%h -- "${files[@]}" 2>/dev/null)
[[ -n $rev ]] || { echo unknown; exit 0; }
git diff --quiet HEAD -- "${files[@]}" 2>/dev/null || rev="$rev+"
echo "$rev"
