#!/usr/bin/env bash
# test_reports.sh — the generated reports reproduce (target test-reports):
#   1. docs/synth.md's generator, run on a small fixed set of result files
#      (tests/reports/synth/), writes exactly tests/reports/synth/expected.md (the machine,
#      date and tool-version lines aside); with one result file left out, or one figure
#      missing from a file, it stops naming the file (and the key) instead of writing a
#      report without that section or with "?";
#   2. docs/formal.md's generator (formal/run_formal.sh --summary-only) on a fixed
#      results.txt writes exactly tests/reports/formal/expected.md;
#   3. every committed report was generated from the chip's current sources: the
#      revision it records equals scripts/chip_rev.sh's (a report made before the last
#      change of the RTL is stale and fails here; regenerate it with its make target).
set -uo pipefail
cd "$(dirname "$0")/.."
. scripts/lib.sh
T=${OUT:-build/test-reports}
rm -rf "$T" && mkdir -p "$T"
mask() { grep -v -e '^do not edit by hand. Machine: ' -e '^Tools: ' "$1"; }

# 1. synth
fx=tests/reports/synth
if syn/synth_report.sh "$T/synth.md" "$fx"/*.txt 2>"$T/synth.err" &&
  diff <(mask "$fx/expected.md") <(mask "$T/synth.md") >"$T/synth.diff"; then
  pass report-synth-reproduces "$(grep -c . "$T/synth.md") lines, equal to $fx/expected.md"
else
  fail report-synth-reproduces "$(head -c 400 "$T/synth.err" "$T/synth.diff")"
fi
files=()
for f in "$fx"/*.txt; do [[ $f == */latency-W8-R1.txt ]] || files+=("$f"); done
if ! syn/synth_report.sh "$T/missing.md" "${files[@]}" 2>"$T/missing.err" && [[ ! -e $T/missing.md ]] &&
  grep -q "latency-W8-R1.txt" "$T/missing.err"; then
  pass report-synth-missing-file "a result left out stops the report: $(head -1 "$T/missing.err")"
else
  fail report-synth-missing-file "the report was written without latency-W8-R1: $(cat "$T/missing.err")"
fi
mkdir -p "$T/nokey" && cp "$fx"/*.txt "$T/nokey/" && sed -i '/^icetime_mhz=/d' "$T/nokey/hx8k-W16-R1.txt"
if ! syn/synth_report.sh "$T/nokey.md" "$T/nokey"/*.txt 2>"$T/nokey.err" && [[ ! -e $T/nokey.md ]] &&
  grep -q "hx8k-W16-R1.txt: no value for icetime_mhz" "$T/nokey.err"; then
  pass report-synth-missing-figure "a missing figure stops the report: $(head -1 "$T/nokey.err")"
else
  fail report-synth-missing-figure "no stop on a missing icetime figure: $(cat "$T/nokey.err")"
fi

# 2. formal
mkdir -p "$T/formal" && cp tests/reports/formal/results.txt tests/reports/formal/chip_rev.txt "$T/formal/"
if SF_FORMAL_OUT=$T/formal formal/run_formal.sh --summary-only >/dev/null 2>"$T/formal.err" &&
  diff <(mask tests/reports/formal/expected.md) <(mask "$T/formal/summary.md") >"$T/formal.diff"; then
  pass report-formal-reproduces "$(grep -c . "$T/formal/summary.md") lines, equal to tests/reports/formal/expected.md"
else
  fail report-formal-reproduces "$(head -c 400 "$T/formal.err" "$T/formal.diff")"
fi
rm "$T/formal/chip_rev.txt"
if ! SF_FORMAL_OUT=$T/formal formal/run_formal.sh --summary-only >/dev/null 2>"$T/formal2.err"; then
  pass report-formal-needs-its-results "without the run's chip revision it stops: $(head -1 "$T/formal2.err")"
else
  fail report-formal-needs-its-results "wrote a report without knowing which chip was proved"
fi

# 3. the committed reports are current
now=$(scripts/chip_rev.sh)
# recorded FILE KEY -> the revision the report records after KEY
recorded() { sed -n "s|^$2\([0-9a-f+]*\).*|\1|p" "$1" 2>/dev/null | head -1; }
for r in docs/synth.md:"Chip measured: rtl/ at commit " docs/formal.md:"Chip proved: rtl/ at commit " \
  docs/asic.md:"Chip measured: rtl/ at commit "; do
  f=${r%%:*} key=${r#*:}
  got=$(recorded "$f" "$key")
  if [[ -n $got && $got == "$now" ]]; then
    pass "report-current-${f##*/}" "$f was generated from the chip at $got, the current sources"
  else
    fail "report-current-${f##*/}" "$f records the chip at '${got:-nothing}', the sources are at $now: regenerate it"
  fi
done
# the same comparison on the fixture report (chip 0000000) must call it stale
old=$(recorded tests/reports/synth/expected.md "Chip measured: rtl/ at commit ")
if [[ $old == 0000000 && $old != "$now" ]]; then
  pass report-current-check-fails "the fixture report records chip $old, which the check calls stale (sources at $now)"
else
  fail report-current-check-fails "the staleness check read '$old' from the fixture"
fi
# 4. the README's figures are checked by the runner (tests/run_all.sh --readme): a README
#    that states the right figures for a one-target run passes, one that states a wrong
#    target count fails
printf '`make test` takes about 1 minutes on a 2-core machine (1 targets, about %d checks;\n' \
  "$(tests/run_all.sh test-layers | tail -1 | awk '{print $1 + $3}')" >"$T/README-good.md"
sed 's/(1 targets/(2 targets/' "$T/README-good.md" >"$T/README-bad.md"
good=$(tests/run_all.sh --readme "$T/README-good.md" test-layers | grep readme-figures)
bad=$(tests/run_all.sh --readme "$T/README-bad.md" test-layers | grep readme-figures)
if [[ $good == PASS* && $bad == FAIL* ]]; then
  pass readme-figures-checked "right figures pass, a wrong target count fails: ${bad#FAIL }"
else
  fail readme-figures-checked "good: '$good'; bad: '$bad'"
fi
((fails == 0))
