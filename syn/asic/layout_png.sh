#!/usr/bin/env bash
# layout_png.sh LAYOUT.gds OUT.png [WIDTH HEIGHT] — a picture of the placed-and-routed
# layout, drawn by KLayout in batch mode (syn/asic/layout_png.py).
set -euo pipefail
[[ $# -ge 2 ]] || { echo "usage: layout_png.sh LAYOUT.gds OUT.png [WIDTH HEIGHT]" >&2; exit 2; }
gds=$1 png=$2 w=${3:-1400} h=${4:-1000}
here=$(cd "$(dirname "$0")" && pwd)
[[ -s $gds ]] || { echo "layout_png.sh: $gds: missing or empty" >&2; exit 1; }
command -v klayout >/dev/null || { echo "layout_png.sh: klayout not found (make deps-asic)" >&2; exit 1; }
rm -f "$png"
# KLayout's batch mode needs no display; a view without one is refused by some builds,
# so fall back to a virtual X server.
if ! klayout -b -rd gds="$gds" -rd png="$png" -rd width="$w" -rd height="$h" -r "$here/layout_png.py" \
     || [[ ! -s $png ]]; then
  command -v xvfb-run >/dev/null || { echo "layout_png.sh: klayout failed and xvfb-run not found" >&2; exit 1; }
  xvfb-run -a klayout -b -rd gds="$gds" -rd png="$png" -rd width="$w" -rd height="$h" -r "$here/layout_png.py"
fi
[[ -s $png ]] || { echo "layout_png.sh: klayout wrote no $png" >&2; exit 1; }
echo "layout_png.sh: $png"
