#!/usr/bin/env bash
# The main demo (`make run`): harmonic fields of a shipped street map by the digital solvers, and
# paths planned on them for k = 0, 0.5 and 1 (eq. 9), with pictures; then the same map on the
# emulated chip (rtl + analog array in one SystemC co-simulation, docs/cosim.md): the host driver
# programs the 256x256 array with the map at its own size, lets it settle, reads every node
# through sixteen 12-bit converters working in parallel; then plans with successive goal
# expansion, the chip's own descent across rounds resolving every reachable cell, with no plateau
# search and no digital field (docs/chip-driver.md, "A complete field through the chip").
set -euo pipefail
build="${1:-build}"
hfgrid="$build/bin/hfgrid"
map="data/maps/Berlin_1_256.map"
out="out/demo"
mkdir -p "$out"
goal="128,127"
# Starts: the start cells of the map's longest benchmark scenarios (free cells by construction).
# (one awk that stops by itself: under pipefail a `| head` would end the demo whenever the writer
# was still writing when head closed the pipe, SIGPIPE's exit 141)
awk -F'\t' 'NR > 1 && $1 >= 60 && n++ % 40 == 0 { print $5 "," $6; if (++k == 8) exit }' \
  data/maps/Berlin_1_256.map.scen > "$out/starts.txt"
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
  > "$out/scen.json"
head -c 300 "$out/scen.json"; echo
echo "-- the emulated chip: Berlin at its own size on the 256x256 array, Neumann obstacles, clamp"
echo "   switches on the rail topology, sixteen 12-bit SAR converters in parallel; settle, read out,"
echo "   score against the digital field"
chip_goal="126,130"
"$hfgrid" cosim --map "$map" --goal "$chip_goal" --array 256 --adcs 16 --bc neumann --adc-bits 12 \
  --json > "$out/chip_cosim.json"
grep -o -m 1 '"cycles":[0-9]*\|"settle_cycles":[0-9]*\|"readout_cycles":[0-9]*\|"max_lsb_error_vs_reference":[0-9.e-]*' \
  "$out/chip_cosim.json" > "$out/chip_cosim_keys.txt" || true
head -n 4 "$out/chip_cosim_keys.txt"
echo "-- a complete field through the chip (goal expansion, Dirichlet obstacles, kT/C noise on) and"
echo "   paths from the same starts, every step from the chip's read-outs; the picture shows the rounds"
"$hfgrid" plan --map "$map" --starts "$out/starts.txt" --goal "$chip_goal" --backend chip --complete --array 256 \
  --adcs 16 --adc-bits 12 --noise-seed 1 --png "$out/paths_chip.png" --json > "$out/paths_chip.json"
grep -o '"reached":[a-z]*\|"validity_percent":[0-9.]*\|"rounds":[0-9]*' "$out/paths_chip.json" | sort | uniq -c
echo "pictures and fields written to $out/"
