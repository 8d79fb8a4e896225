#!/usr/bin/env bash
# fn_length.sh — the project's function length rule: no C/C++ function body over MAX
# lines (default 100). A body opens with "{" at column 0 and closes with "}" at column
# 0 (that is how every function in this code base is laid out); its length is the
# lines after the "{" up to and including the "}" (struct and array initializers that open with "{" at column 0
# are counted too, so a table over MAX lines is reported as well).
#
#   tests/fn_length.sh [--exempt LIST] [MAX] FILE...
#                                      one "FAIL fn-length FILE:LINE NAME: N lines
#                                      (limit MAX)" per long body, else one PASS line;
#                                      exit status 1 when any body is too long
#
# LIST (tests/fn_length_exempt.txt) names the bodies that may be longer, one a line,
# "FILE NAME reason": each is reported as a PASS with its reason, and an entry whose
# body is no longer too long (or gone) fails, so the list cannot outlive its reason.
#
# Every run starts with the self-test (the check must be able to fail): a generated
# temporary file with a 101-line function must be reported at the limit 100 (with
# status 1), its 100-line neighbour must not, and the limit 101 must pass it.
#
# NAME is the function's name: the last identifier before "(" on the lines above the
# "{" (the declaration may span several lines), or "?" when there is none.
set -uo pipefail
. "$(dirname "$0")/../scripts/lib.sh"

# awk over the files: prints "FILE:LINE NAME N" for each body over max lines.
long_bodies() {
  local max=$1
  shift
  awk -v max="$max" '
    FNR == 1 { depth_open = 0; head = "" }
    !depth_open && /^\{/ {
      start = FNR; name = "?"; depth_open = 1
      s = head
      gsub(/__attribute__[ \t]*\(\([^)]*\)\)/, "", s)
      if (match(s, /[A-Za-z_][A-Za-z0-9_:~]*[ \t]*\(/)) {
        # the identifier right before the first "(" of the declaration
        t = substr(s, RSTART, RLENGTH)
        sub(/[ \t]*\($/, "", t)
        name = t
      }
      next
    }
    depth_open && /^\}/ {
      n = FNR - start
      if (n > max)
        printf "%s:%d %s %d\n", FILENAME, start, name, n
      depth_open = 0; head = ""
      next
    }
    !depth_open {
      # the declaration lines above a body: reset at a blank line or a line ending
      # a statement or a comment, so only the current declaration is kept
      if ($0 ~ /^[ \t]*$/ || $0 ~ /;[ \t]*$/ || $0 ~ /\*\/[ \t]*$/ || $0 ~ /^#/)
        head = ""
      else
        head = head " " $0
    }
  ' "$@"
}

# fn_length MAX FILE...: the report and its status.
fn_length() {
  local max=$1
  shift
  local out file_line name n bad=0 nex=0 why ef en er
  out=$(long_bodies "$max" "$@") || { fail fn-length "awk failed on $*"; return 1; }
  while read -r file_line name n; do
    [[ -z $file_line ]] && continue
    why=$(awk -v f="${file_line%:*}" -v n="$name" '$1 == f && $2 == n { $1 = $2 = ""; sub(/^  /, ""); print; exit }' \
      "${exempt:-/dev/null}")
    if [[ -n $why ]]; then
      pass "fn-length-exempt $file_line $name" "$n lines, exempt: $why"
      nex=$((nex + 1))
    else
      fail "fn-length $file_line $name" "$n lines (limit $max)"
      bad=1
    fi
  done <<<"$out"
  if [[ -n ${exempt:-} ]]; then
    while read -r ef en er; do
      [[ -z $ef || $ef == \#* ]] && continue
      grep -q "^$ef:[0-9]* $en " <<<"$out" ||
        { fail "fn-length-exempt $ef $en" "listed in $exempt but not over $max lines (drop the entry)"; bad=1; }
    done <"$exempt"
  fi
  ((bad == 0)) && pass fn-length "$# files, every function body at most $max lines$( ((nex)) && echo " but the $nex exempt in $exempt")"
  return $bad
}

# Appends to FILE a function NAME whose body is BODY lines long (as counted above).
write_function() {
  local file=$1 name=$2 body=$3 i
  {
    echo "static int $name(int x)"
    echo "{"
    for ((i = 0; i < body - 1; i++)); do echo "    x += $i;"; done
    echo "}"
  } >>"$file"
}

self_test() {
  local tmp out
  tmp=$(mktemp -d)
  trap 'rm -rf "$tmp"' RETURN
  write_function "$tmp/canary.c" canary_101 101
  write_function "$tmp/canary.c" fits_100 100
  out=$(exempt='' SF_TEST_PREFIX='' fn_length 100 "$tmp/canary.c")
  if grep -qx "FAIL fn-length $tmp/canary.c:2 canary_101: 101 lines (limit 100)" <<<"$out" &&
     ! grep -q fits_100 <<<"$out"; then
    pass fn-length-canary "a 101-line function is reported, a 100-line one is not"
  else
    fail fn-length-canary "unexpected report: $out"
  fi
  out=$(exempt='' SF_TEST_PREFIX='' fn_length 100 "$tmp/canary.c" 2>&1 >/dev/null; echo "rc=$?")
  check fn-length-canary-status "$([[ $out == rc=1 ]]; echo $?)" "exit status 1 on a long function"
  printf '%s canary_101 a test entry\n%s fits_100 a stale entry\n' "$tmp/canary.c" "$tmp/canary.c" >"$tmp/exempt.txt"
  out=$(exempt=$tmp/exempt.txt SF_TEST_PREFIX='' fn_length 100 "$tmp/canary.c")
  if grep -q "^PASS fn-length-exempt $tmp/canary.c:2 canary_101: 101 lines, exempt: a test entry" <<<"$out" &&
     grep -q "^FAIL fn-length-exempt $tmp/canary.c fits_100: listed" <<<"$out"; then
    pass fn-length-canary-exempt "an exempt body passes with its reason, a stale entry fails"
  else
    fail fn-length-canary-exempt "unexpected report: $out"
  fi
  out=$(exempt='' SF_TEST_PREFIX='' fn_length 101 "$tmp/canary.c")
  check fn-length-canary-limit "$([[ $out == "PASS fn-length: 1 files, every function body at most 101 lines" ]]; echo $?)" \
    "MAX 101 passes the same file"
}

max=100 exempt=""
if [[ ${1:-} == --exempt ]]; then
  exempt=$2
  [[ -f $exempt ]] || { echo "fn_length.sh: $exempt: no such file" >&2; exit 2; }
  shift 2
fi
if [[ ${1:-} =~ ^[0-9]+$ ]]; then
  max=$1
  shift
fi
if (($# == 0)); then
  echo "usage: tests/fn_length.sh [--exempt LIST] [MAX] FILE..." >&2
  exit 2
fi
self_test
fn_length "$max" "$@" || :
finish
