#!/usr/bin/env bash
# run_all.sh [--readme FILE] TARGET... — run each test target with make, keep its output
# in build/logs/TARGET.log, count the "PASS <check>" and "FAIL <check>" lines it prints,
# and end with the one line "N passed, N failed". A target that exits non-zero
# without printing a FAIL line (a build error, a crash) counts as one failure.
# --readme FILE (make test): FILE's line "`make test` takes about M minutes on a 2-core
# machine (T targets, about C checks" is checked against this run, as one more check:
# T exactly, C within 15 %, M within a factor of 2 (and a minute) of the wall time.
set -uo pipefail
mkdir -p build/logs
readme=""
if [[ ${1:-} == --readme ]]; then readme=$2; shift 2; fi
pass=0 fail=0 t0=$(date +%s)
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
if [[ -n $readme ]]; then
  line=$(grep -o 'take[s]* about [0-9]* minutes on a 2-core machine ([0-9]* targets, about [0-9]* checks' "$readme" | head -1)
  read -r m nt nc < <(sed 's/.*about \([0-9]*\) minutes.*(\([0-9]*\) targets, about \([0-9]*\) checks/\1 \2 \3/' <<<"$line")
  mins=$(( ($(date +%s) - t0 + 30) / 60 ))
  checks=$((pass + fail))
  if [[ -n $line ]] && ((nt == $# && nc * 100 >= checks * 85 && nc * 100 <= checks * 115 && mins <= 2 * m + 1 && mins * 2 + 2 >= m)); then
    echo "PASS readme-figures: $readme says $m minutes, $nt targets, about $nc checks; this run: $mins minutes, $# targets, $checks checks"
    pass=$((pass + 1))
  else
    echo "FAIL readme-figures: $readme says '${line:-nothing}'; this run: $mins minutes, $# targets, $checks checks"
    fail=$((fail + 1))
  fi
fi
echo "$pass passed, $fail failed"
((fail == 0))
