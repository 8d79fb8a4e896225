#!/usr/bin/env bash
# test_layers.sh [ROOT] — every #include "x.h" of the C and C++ sources under ROOT
# (default: the repository) names a header of its own folder or of a layer its folder
# may use, as mk/layers.mk says; an include of a higher layer is an upward dependency.
# Then the canary: a copy of the tree with one upward include planted must fail.
# Prints PASS/FAIL lines (tests/run_all.sh).
set -uo pipefail
root=${1:-.}
self=$0

# The folders of the table (every LAYER_DEPS_<folder> line of mk/layers.mk).
folders() { sed -n 's/^LAYER_DEPS_\([a-z]*\) *:=.*/\1/p' "$1/mk/layers.mk" | tr '\n' ' '; }

# check ROOT: prints one line per upward include, exits 1 if there is any.
check() {
  local r=$1 dirs
  dirs=$(folders "$r")
  # header -> folder map: every .h in a layer or bench folder (first path component)
  local hdrs
  hdrs=$(cd "$r" && find $dirs -name '*.h' 2>/dev/null)
  (cd "$r" && find $dirs \( -name '*.c' -o -name '*.h' -o -name '*.cpp' \) 2>/dev/null) |
  while read -r f; do
    grep -o '^[[:space:]]*#[[:space:]]*include[[:space:]]*"[^"]*"' "$r/$f" | sed 's/.*"\(.*\)"/\1/' | while read -r inc; do
      echo "$f $inc"
    done
  done | awk -v hdrs="$hdrs" -v tablefile="$r/mk/layers.mk" '
    BEGIN {
      while ((getline line < tablefile) > 0) {
        if (line ~ /^LAYER_DEPS_[a-z]+ *:=/) {
          n = split(line, w, /[ \t]+/); name = w[1]; sub(/^LAYER_DEPS_/, "", name)
          allowed[name] = " " name " "
          for (i = 3; i <= n; i++) allowed[name] = allowed[name] w[i] " "
        }
      }
      n = split(hdrs, h, "\n")
      for (i = 1; i <= n; i++) {
        base = h[i]; sub(/.*\//, "", base)
        top = h[i]; sub(/\/.*/, "", top)
        if (!(base in where)) where[base] = top; else if (where[base] != top) where[base] = where[base] "," top
      }
    }
    {
      f = $1; inc = $2; base = inc; sub(/.*\//, "", base)
      from = f; sub(/\/.*/, "", from)
      if (!(base in where)) next              # system, generated or Verilator headers
      if (from == "tests") next                # tests may include anything
      split(where[base], tops, ",")
      ok = 0
      for (t in tops) if (index(allowed[from], " " tops[t] " ")) ok = 1
      if (!ok) { printf "%s includes \"%s\" (%s): %s may use only%s\n", f, inc, where[base], from, allowed[from]; bad = 1 }
    }
    END { exit bad }'
}

out=$(check "$root")
if [[ $? -eq 0 ]]; then
  dirs=$(folders "$root")
  n=$(cd "$root" && grep -rhoE '^[[:space:]]*#[[:space:]]*include[[:space:]]*"' $dirs 2>/dev/null | wc -l)
  echo "PASS layers: $n includes in $dirs follow mk/layers.mk"
else
  echo "FAIL layers: upward includes:"; echo "$out" | head -20 | sed 's/^/    /'
  fails=1
fi

# Canary: plant an include of the scene layer in the C model; the check must refuse it.
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
(cd "$root" && tar cf - mk/layers.mk $(folders "$root") 2>/dev/null) | (cd "$tmp" && tar xf -)
sed -i '0,/#include "sf_kd.h"/s//#include "sf_kd.h"\n#include "sf_scene.h"/' "$tmp/cmodel/sf_kd.c"
if cout=$(check "$tmp"); then
  echo "FAIL layers canary: cmodel/sf_kd.c including scene/sf_scene.h was not reported"
  fails=1
elif grep -q 'cmodel/sf_kd.c includes "sf_scene.h"' <<<"$cout"; then
  echo "PASS layers canary: an upward include (cmodel/sf_kd.c -> scene/sf_scene.h) is reported"
else
  echo "FAIL layers canary: reported something else: $cout"
  fails=1
fi
exit ${fails:-0}
