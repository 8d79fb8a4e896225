#!/usr/bin/env bash
# run_fuzz.sh MODE SECS TARGET... — run the libFuzzer targets built in build/fuzz/.
#
# MODE smoke (make test): per target, replay the committed corpus and every
#   regression input once (a crash there is a regression), then fuzz for SECS
#   seconds from a scratch copy of the corpus; prints one PASS/FAIL line each.
# MODE long (make fuzz): fuzz each target for SECS seconds or FUZZ_RUNS executions,
#   whichever comes first, keeping a growing corpus in build/fuzz/work/<target>/,
#   and append "target execs seconds exec/s" to build/fuzz/report.txt.
# MODE canary: run build/fuzz/canary_<target> (a planted bug) for at most SECS
#   seconds and PASS only if the fuzzer reports it: the smoke check can fail.
# A run fails on any crash, leak, sanitizer report, timeout (-timeout, a hang) or
# out-of-memory (-rss_limit_mb / -malloc_limit_mb: a parser must not allocate from
# a header field before checking it against the file size). The failing input is
# kept in build/fuzz/artifacts/<target>/ — copy it into tests/fuzz/regress/<target>/
# once fixed.
set -uo pipefail
mode=$1 secs=$2
shift 2
B=build/fuzz
runs=${FUZZ_RUNS:-10000000}
# Limits: 512 MB per allocation and 1.5 GB resident are far above what any
# corpus-sized input needs, far below what a trusted-header bug would allocate.
LIMITS=(-rss_limit_mb=1536 -malloc_limit_mb=512 -timeout=10 -max_len=65536 -print_final_stats=1)
status=0

execs_of() { sed -n 's/^stat::number_of_executed_units: *//p' "$1" | tail -n1; }

for t in "$@"; do
  bin=$B/fuzz_$t
  corpus=tests/fuzz/corpus/$t regress=tests/fuzz/regress/$t
  art=$B/artifacts/$t/ log=$B/logs/$t.$mode.log
  mkdir -p "$art" "$B/logs"
  if [[ $mode == canary ]]; then
    work=$B/smoke/canary_$t
    rm -rf "$work" "$B/artifacts/canary_$t" && mkdir -p "$work" "$B/artifacts/canary_$t"
    cp "$corpus"/* "$work"/ 2>/dev/null
    if nice "$B/canary_$t" "${LIMITS[@]}" -artifact_prefix="$B/artifacts/canary_$t/" -max_total_time="$secs" \
         "$work" >"$log" 2>&1; then
      echo "FAIL fuzz-canary-$t: the planted bug went unnoticed for ${secs}s; the smoke run could not fail"
      status=1
    elif grep -q 'ERROR: AddressSanitizer: heap-buffer-overflow' "$log" && ls "$B/artifacts/canary_$t"/crash-* >/dev/null 2>&1; then
      echo "PASS fuzz-canary-$t: planted out-of-bounds read found after $(sed -n 's/^#\([0-9]*\).*/\1/p' "$log" | tail -n1) executions, input saved"
    else
      echo "FAIL fuzz-canary-$t: the canary failed for another reason; see $log"
      status=1
    fi
  elif [[ $mode == smoke ]]; then
    files=()
    for f in "$corpus"/* "$regress"/*; do [[ -f $f ]] && files+=("$f"); done
    if "$bin" "${LIMITS[@]}" -artifact_prefix="$art" "${files[@]}" >"$log" 2>&1; then
      echo "PASS fuzz-replay-$t: ${#files[@]} corpus and regression inputs run clean"
    else
      echo "FAIL fuzz-replay-$t: a committed input crashes or breaks the contract; see $log"
      grep -m3 -E 'ERROR|runtime error|contract violated|SUMMARY' "$log" | sed 's/^/    /'
      status=1
    fi
    work=$B/smoke/$t
    rm -rf "$work" && mkdir -p "$work" && cp "$corpus"/* "$work"/ 2>/dev/null
    if nice "$bin" "${LIMITS[@]}" -artifact_prefix="$art" -max_total_time="$secs" "$work" >"$log" 2>&1; then
      echo "PASS fuzz-smoke-$t: $(execs_of "$log") executions in ${secs}s, no crash, hang, leak or sanitizer report"
    else
      echo "FAIL fuzz-smoke-$t: the fuzzer found a failing input (kept in $art); see $log"
      grep -m3 -E 'ERROR|runtime error|contract violated|SUMMARY' "$log" | sed 's/^/    /'
      status=1
    fi
  else
    work=$B/work/$t
    mkdir -p "$work"
    start=$(date +%s)
    if nice "$bin" "${LIMITS[@]}" -artifact_prefix="$art" -max_total_time="$secs" -runs="$runs" \
         "$work" "$corpus" >"$log" 2>&1; then
      ok=clean
    else
      ok=FAILED; status=1
    fi
    el=$(( $(date +%s) - start )); ((el > 0)) || el=1
    n=$(execs_of "$log")
    printf '%-10s %12s execs %6ss %10s exec/s  %s\n' "$t" "$n" "$el" "$(( ${n:-0} / el ))" "$ok" | tee -a $B/report.txt
  fi
done
exit $status
