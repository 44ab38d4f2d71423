#!/usr/bin/env bash
# Behaviour fingerprint: runs every case of cases.txt and compares, file by file, a SHA-256 of
# each CSV the run wrote and of the physics part of each summary.json with hashes.txt. A
# refactor must leave every line equal; a change that moves the physics on purpose records
# new hashes (--record) and says why in its commit message.
#   tests/behaviour/hashes.sh CLAMPSIM OUT_DIR [--record]
# Wall-clock figures are not behaviour and are left out: summary keys rtf, wall_time_s,
# time_us_*, *_ns, tree_load_s, trees_from_cache, render_s, warnings, and every results key or CSV
# column that names a time measurement (see TIMING below).
set -euo pipefail
exe=$1
out=$2
mode=${3:-check}
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
cd "$root"
TIMING='(^|[._])(ns|us|ms|rtf|wall|speedup|cpu|cpu_us|time_us|wall_s|build_s|load_s|render_s)([._]|$)|_us($|[._])|_ms($|[._])|^rtf|speedup|wall_time|cpu_'

# The physics of a summary: no wall-clock keys, no paths that name the output folder.
summary_physics() {
  jq -S --arg re "$TIMING" '
    del(.wall_time_s, .rtf, .log, .render_s, .warnings, .output_files)
    | if .clamp_monitor then .clamp_monitor |= del(.time_us_mean, .time_us_max, .tree_load_s, .trees_from_cache) else . end
    | if .results then .results |= with_entries(select(.key | test($re) | not)) else . end' "$1"
}

# A CSV without its timing columns.
csv_physics() {
  awk -F, -v re="$TIMING" 'NR == 1 { for (i = 1; i <= NF; ++i) keep[i] = ($i !~ re) }
    { line = ""; sep = ""; for (i = 1; i <= NF; ++i) if (keep[i]) { line = line sep $i; sep = "," }
      print line }' "$1"
}

mkdir -p "$out"
actual=$(mktemp)
trap 'rm -f "$actual"' EXIT
n=0
while read -r line; do
  [[ -z "$line" || "$line" == \#* ]] && continue
  read -r -a words <<<"$line"
  script=${words[0]}
  n=$((n + 1))
  dir="$out/case$n"
  rm -rf "$dir"
  if ! "$exe" run "${words[@]}" --out "$dir" >"$dir.stdout" 2>"$dir.stderr"; then
    echo "hashes.sh: '$line' failed:" >&2
    tail -5 "$dir.stderr" >&2
    echo "$line | run failed" >>"$actual"
    continue
  fi
  while IFS= read -r f; do
    rel=${f#"$dir"/}
    case "$f" in
      *.csv) h=$(csv_physics "$f" | sha256sum | cut -c1-16) ;;
      */summary.json) h=$(summary_physics "$f" | sha256sum | cut -c1-16) ;;
      *) continue ;;
    esac
    echo "$line | $rel $h" >>"$actual"
  done < <(find "$dir" -type f \( -name '*.csv' -o -name summary.json \) | LC_ALL=C sort)
done <"$here/cases.txt"

if [[ "$mode" == --record ]]; then
  { echo "# Written by tests/behaviour/hashes.sh --record; one line per output file of each case."
    cat "$actual"; } >"$here/hashes.txt.tmp"
  mv "$here/hashes.txt.tmp" "$here/hashes.txt"
  echo "recorded $(wc -l <"$actual") hashes of $n cases"
  exit 0
fi
if diff <(grep -v '^#' "$here/hashes.txt") "$actual" >"$out/hashes.diff"; then
  echo "behaviour unchanged: $(wc -l <"$actual") output files of $n cases match"
else
  echo "behaviour changed (< recorded, > now):" >&2
  cat "$out/hashes.diff" >&2
  exit 1
fi
