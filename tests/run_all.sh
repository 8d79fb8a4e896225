#!/usr/bin/env bash
# run_all.sh TARGET... — run each test target with make, keep its output in
# build/logs/TARGET.log, count the "PASS <check>" and "FAIL <check>" lines it prints,
# and end with the one line "N passed, N failed". A target that exits non-zero
# without printing a FAIL line (a build error, a crash) counts as one failure.
set -uo pipefail
mkdir -p build/logs
pass=0 fail=0
jobs=${JOBS:-$(nproc)}
for t in "$@"; do
  log=build/logs/$t.log
  start=$(date +%s)
  make --no-print-directory -s -j"$jobs" "$t" >"$log" 2>&1
  rc=$?
  p=$(grep -c '^PASS ' "$log")
  f=$(grep -c '^FAIL ' "$log")
  if ((rc != 0 && f == 0)); then
    f=1
    echo "FAIL $t: exited $rc without a FAIL line; last lines of $log:"
    tail -n 15 "$log" | sed 's/^/    /'
  fi
  grep '^FAIL ' "$log" | head -n 20
  printf '%-24s %4d passed, %d failed  (%ds)\n' "$t" "$p" "$f" $(( $(date +%s) - start ))
  pass=$((pass + p)); fail=$((fail + f))
done
echo "$pass passed, $fail failed"
((fail == 0))
