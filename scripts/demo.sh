#!/usr/bin/env bash
# The main job on the data that ships with eva: install packages, build, then
# generate the paper's benchmark worlds, load them and the shipped real maps
# (PCD, OctoMap), print a table of what was read and how fast the distance
# field was built, and draw ESDF slices. Results go to out/demo/.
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
for map in "$OUT"/forest_0.40.yaml "$OUT"/gate.yaml "$OUT"/ring.yaml "$OUT"/gap.yaml; do
  name=$(basename "$map" .yaml)
  "$EVA" map slice "$map" --z 1.0 --max-distance 2 --out "$OUT/slice_$name.png" --force
done
"$EVA" map slice maps/kr_forest_70.pcd --z 13.5 --max-distance 2 --out "$OUT/slice_kr_forest_70.png" --force
"$EVA" map slice maps/octomap_geb079.bt --z 1.0 --max-distance 2 --out "$OUT/slice_geb079.png" --force

python3 - "$OUT/maps.jsonl" <<'PY'
import json, os, sys
rows = [json.loads(line) for line in open(sys.argv[1]) if line.strip()]
head = f"{'map':<22} {'format':<8} {'read':>8} {'grid':>13} {'res m':>6} {'occupied':>9} {'ESDF ms':>8} {'Mvox/s':>7} {'d min m':>8} {'d max m':>8}"
print(head)
print("-" * len(head))
for r in rows:
    grid = "x".join(str(d) for d in r["dims"])
    rate = r["voxels"] / r["esdf_ms"] / 1e3 if r["esdf_ms"] > 0 else float("nan")
    print(f"{os.path.basename(r['path']):<22} {r['format']:<8} {r['points']:>8} {grid:>13} {r['resolution']:>6.2f} "
          f"{r['occupied_voxels']:>9} {r['esdf_ms']:>8.1f} {rate:>7.1f} {r['min_distance']:>8.3f} {r['max_distance']:>8.3f}")
PY
echo "eva demo: results in $OUT (maps.jsonl, slice_*.png)" >&2
