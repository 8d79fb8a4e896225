#!/usr/bin/env bash
# run_valgrind.sh CANARY TREE_HARNESS SOAK — the Verilated harnesses under valgrind
# (memcheck: invalid reads/writes, uninitialised values, definite leaks), since
# Verilator's runtime is not built with ASan. First the canary (a heap overread)
# must be caught, then the tree harness and the soak must run clean.
set -uo pipefail
canary=$1 tree=$2 soak=$3
VG=(valgrind -q --error-exitcode=99 --leak-check=full --errors-for-leak-kinds=definite)
log=build/reliab/valgrind.log
: >"$log"
status=0
"${VG[@]}" "$canary" >>"$log" 2>&1; rc=$?
if ((rc == 99)); then
  echo "PASS valgrind-can-fail: a one-past-the-end heap read is reported (exit 99)"
else
  echo "FAIL valgrind-can-fail: valgrind did not report the canary's overread (exit $rc)"; status=1
fi
for run in "tree-harness|$tree --random 16x8 --frames 4 --seed 5" "soak|$soak --beats 2e4 --seed 5"; do
  name=${run%%|*} cmd=${run#*|}
  out=$("${VG[@]}" $cmd 2>&1); rc=$?
  printf '=== %s\n%s\n' "$cmd" "$out" >>"$log"
  if ((rc == 0)) && ! grep -q '^==[0-9]*==' <<<"$out"; then
    echo "PASS valgrind-$name: $(tail -n1 <<<"$out" | cut -c1-160)"
  else
    echo "FAIL valgrind-$name: exit $rc; see $log"; grep -m5 '^==' <<<"$out" | sed 's/^/    /'; status=1
  fi
done
exit $status
