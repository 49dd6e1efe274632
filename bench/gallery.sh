#!/usr/bin/env bash
# The gallery: reconstructs every point set in ../shared/data/paper and ../shared/data/synthetic
# with the CLI, renders each to build/gallery/<folder>_<name>.png (plus the result JSON next to
# it), and writes build/gallery/index.html with the pictures and their counts, for a person to
# look at. Run after the build:
#
#   bench/gallery.sh                               # default method (fitconnect), default layers
#   METHOD=hnn-crust bench/gallery.sh              # another method
#   LAYERS=points,curves,fits,noise bench/gallery.sh
#
# Environment: BUILD (build folder, default build), DATA (default ../shared/data), METHOD,
# LAYERS (see `fitconnect render --help`), SIZE (longer side in px, default 800).
# Exit code 0 even when single cases fail: a failure is shown in the gallery, in red.
set -euo pipefail
cd "$(dirname "$0")/.."

BUILD=${BUILD:-build}
DATA=${DATA:-../shared/data}
METHOD=${METHOD:-fitconnect}
LAYERS=${LAYERS:-default}
SIZE=${SIZE:-800}
BIN=$BUILD/fitconnect
OUT=$BUILD/gallery

if [[ ! -x $BIN ]]; then
  echo "gallery: $BIN not found; build first (cmake --build $BUILD)" >&2
  exit 2
fi
if [[ ! -d $DATA ]]; then
  echo "gallery: shared data not found at $DATA (set DATA=...)" >&2
  exit 2
fi
mkdir -p "$OUT"

html_escape() { sed -e 's/&/\&amp;/g' -e 's/</\&lt;/g' -e 's/>/\&gt;/g'; }

cells=""
count=0
failed=0
for folder in paper synthetic; do
  for file in "$DATA/$folder"/*.txt; do
    [[ -e $file ]] || continue
    name="${folder}_$(basename "$file" .txt)"
    count=$((count + 1))
    set +e
    summary=$("$BIN" reconstruct "$file" --method "$METHOD" --details -o "$OUT/$name.json" \
              --render "$OUT/$name.png" --layers "$LAYERS" --size "$SIZE" 2>"$OUT/$name.err")
    rc=$?
    set -e
    if [[ $rc -eq 0 ]]; then
      # The summary's first line has the counts and time; the "removed:" line the outliers.
      counts=$(printf '%s\n' "$summary" | head -n 1)
      removed=$(printf '%s\n' "$summary" | grep -m 1 'removed:' | sed 's/^ *//' || true)
      text="$(printf '%s' "$counts" | html_escape)<br>$(printf '%s' "$removed" | html_escape)"
      cells+="<figure><a href=\"$name.png\"><img src=\"$name.png\" alt=\"$name\"></a>"
      cells+="<figcaption><b>$folder/$(basename "$file")</b><br>$text</figcaption></figure>"$'\n'
      echo "gallery: $folder/$(basename "$file"): $counts"
    else
      failed=$((failed + 1))
      err=$(head -c 600 "$OUT/$name.err" | html_escape)
      cells+="<figure class=\"fail\"><figcaption><b>$folder/$(basename "$file")</b><br>"
      cells+="failed (exit $rc): $err</figcaption></figure>"$'\n'
      echo "gallery: $folder/$(basename "$file"): FAILED (exit $rc)" >&2
    fi
    rm -f "$OUT/$name.err"
  done
done

cat >"$OUT/index.html.tmp" <<EOF
<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>fitconnect gallery ($METHOD)</title>
<style>
body { font-family: sans-serif; margin: 1em; }
main { display: flex; flex-wrap: wrap; gap: 1em; }
figure { margin: 0; width: 420px; }
figure img { width: 100%; border: 1px solid #ccc; }
figcaption { font-size: 0.85em; }
.fail { color: #b00; }
</style></head><body>
<h1>fitconnect gallery</h1>
<p>Method <code>$METHOD</code>, layers <code>$LAYERS</code>, $count inputs, $failed failed.
Made by <code>bench/gallery.sh</code> on $(date -u '+%Y-%m-%d %H:%M UTC'); click a picture for
full size.</p>
<main>
$cells</main>
</body></html>
EOF
mv "$OUT/index.html.tmp" "$OUT/index.html"
echo "gallery: $count inputs, $failed failed -> $OUT/index.html"
