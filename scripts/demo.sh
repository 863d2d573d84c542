#!/usr/bin/env bash
# The main demo (`make run`): harmonic fields of a shipped street map by the digital solvers, and
# paths planned on them for k = 0, 0.5 and 1 (eq. 9), with pictures. It grows with the project: in
# the end it programs the emulated chip with the map, lets it settle, reads it out, plans paths
# and writes the pictures.
set -euo pipefail
build="${1:-build}"
hfgrid="$build/bin/hfgrid"
map="data/maps/Berlin_1_256.map"
out="out/demo"
mkdir -p "$out"
goal="128,127"
# Starts: the start cells of the map's longest benchmark scenarios (free cells by construction).
awk -F'\t' 'NR > 1 && $1 >= 60 { print $5 "," $6 }' data/maps/Berlin_1_256.map.scen | awk 'NR % 40 == 1' | head -n 8 \
  > "$out/starts.txt"
echo "== hfgrid demo: $map, goal $goal =="
echo "-- the field by multigrid (Dirichlet obstacles), written as phi, log(1 - phi) and a picture"
"$hfgrid" solve --map "$map" --goal "$goal" --bc dirichlet --method mg \
  --out "$out/phi_dirichlet.npy" --out-log "$out/logu_dirichlet.npy" --png "$out/field_dirichlet.png" --json
for k in 0 0.5 1; do
  echo "-- paths for k = $k from $(wc -l < "$out/starts.txt") starts"
  "$hfgrid" plan --map "$map" --starts "$out/starts.txt" --goal "$goal" --bc mixed --k "$k" \
    --png "$out/paths_k$k.png" --json > "$out/paths_k$k.json"
  grep -o '"reached":[a-z]*' "$out/paths_k$k.json" | sort | uniq -c
done
echo "-- 30 benchmark scenarios of the map's .scen file (k = 0.5)"
"$hfgrid" plan --map "$map" --scen data/maps/Berlin_1_256.map.scen --sample 30 --seed 1 --bc mixed --k 0.5 --json \
  | head -c 300; echo
echo "pictures and fields written to $out/"
