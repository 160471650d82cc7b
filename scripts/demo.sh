#!/usr/bin/env bash
# The main job on the data that ships with eva: install packages, build, then
# generate the paper's benchmark worlds, load them and the shipped real maps
# (PCD, OctoMap), print a table of what was read and how fast the distance
# field was built, draw ESDF slices, and plan the reference trajectory (A*
# guide path + Low-level MPC) across each world, with a table of the results
# and a picture of each. Results go to out/demo/.
#   scripts/demo.sh
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh
EVA=${EVA_BUILD_DIR:-build}/cli/eva
OUT=out/demo
mkdir -p "$OUT"

echo "eva demo: generating the paper's worlds in $OUT" >&2
for density in 0.04 0.16 0.28 0.40; do
  "$EVA" map gen forest --density "$density" --seed 1 --out "$OUT/forest_$density.pcd" --force
done
for kind in gate ring gap; do
  "$EVA" map gen "$kind" --out "$OUT/$kind.pcd" --force
done

maps=("$OUT"/forest_0.04.yaml "$OUT"/forest_0.16.yaml "$OUT"/forest_0.28.yaml
      "$OUT"/forest_0.40.yaml "$OUT"/gate.yaml "$OUT"/ring.yaml "$OUT"/gap.yaml
      maps/kr_forest_70.pcd maps/kr_indoor_lab.pcd maps/octomap_geb079.bt)
rm -f "$OUT/maps.jsonl"
for map in "${maps[@]}"; do
  "$EVA" map info "$map" --json | tr -d '\n' >> "$OUT/maps.jsonl"
  echo >> "$OUT/maps.jsonl"
done

echo "eva demo: drawing ESDF slices" >&2
"$EVA" map slice maps/kr_forest_70.pcd --z 13.5 --max-distance 2 --out "$OUT/slice_kr_forest_70.png" --force
"$EVA" map slice maps/octomap_geb079.bt --z 1.0 --max-distance 2 --out "$OUT/slice_geb079.png" --force

echo "eva demo: planning references (A* + Low-level MPC) from start to goal" >&2
for name in forest_0.04 forest_0.16 forest_0.28 forest_0.40 gate ring gap; do
  status=0
  "$EVA" plan reference --scenario "$OUT/$name.yaml" --out "$OUT/reference_$name" --force || status=$?
  if [ "$status" -gt 1 ]; then exit "$status"; fi
done

python3 scripts/demo_tables.py "$OUT"
echo "eva demo: results in $OUT (maps.jsonl, slice_*.png, reference_*/ with guide.csv," \
     "reference.csv, summary.json and reference.png)" >&2
