#!/usr/bin/env bash
# The main demo (`make run`): the harmonic field of a shipped street map, by the digital solvers.
# It grows with the project: in the end it programs the emulated chip with the map, lets it
# settle, reads it out, plans paths and writes the pictures.
set -euo pipefail
build="${1:-build}"
hfgrid="$build/bin/hfgrid"
map="data/maps/Berlin_1_256.map"
out="out/demo"
mkdir -p "$out"
goal="128,127"
echo "== hfgrid demo: $map, goal $goal =="
for bc in dirichlet neumann; do
  "$hfgrid" solve --map "$map" --goal "$goal" --bc "$bc" --method mg \
    --out "$out/phi_$bc.npy" --out-log "$out/logu_$bc.npy" --png "$out/field_$bc.png" --json
done
"$hfgrid" solve --map "$map" --goal "$goal" --bc mixed --k 0.5 --method cholmod --png "$out/field_mixed.png" --json
echo "pictures and fields written to $out/"
