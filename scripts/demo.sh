#!/usr/bin/env bash
# The main job on the data that ships with eva: install packages, build, then
#  1. the maps: generate the paper's benchmark worlds, load them and the
#     shipped real maps (PCD, OctoMap), print what was read and how fast the
#     distance field was built, draw ESDF slices, plan a reference across each;
#  2. replan on logged flights: the flight eva logged (datasets/flights), what
#     would the planner have planned from each logged state, and a re-flight
#     compared with the log; then the real EuRoC V1_02 flight
#     (datasets/logs) in a room around it, re-flown along its route;
#  3. the EASA ablation: the forest suite (4 densities x 2 variants x 3 seeds)
#     and the gap suite, with their tables and plots.
# Results go to out/demo/ (plots under */plots/).
#   scripts/demo.sh
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
# Only what the demo runs: the eva executable and the Python module (scripts/test.sh
# builds the tests and the benchmarks).
EVA_BUILD_TARGETS="eva_cli eva_python" bash scripts/build.sh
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

JOBS=$(nproc)
FLIGHT=datasets/flights/forest-0.16-seed1
echo "eva demo: one flight, then replanning on the logged flight $FLIGHT/flight.bag" >&2
"$EVA" fly "$FLIGHT/forest.yaml" --vehicle quadrotor --sensing range --bag --plot --quiet \
  --out "$OUT/fly" --force
echo
echo "## Replanning on a logged flight ($FLIGHT/flight.bag)"
"$EVA" replan --map "$FLIGHT/forest.yaml" --log "$FLIGHT/flight.bag" --every 50 \
  --vehicle quadrotor --sensing range --plot --out "$OUT/replan" --force
EUROC=datasets/logs/euroc_V102_groundtruth.csv
echo
echo "## Replanning a real flight along its route ($EUROC, in an 8 x 10 x 3.2 m room)"
"$EVA" map gen room --size 8 10 3.2 --out "$OUT/room.pcd" --force
"$EVA" replan --map "$OUT/room.yaml" --log "$EUROC" --every 100 --plot \
  --out "$OUT/replan_euroc" --force
echo
echo "## From Python: the logged flight replanned along its route (scripts/examples/replan_log.py)"
PYTHONPATH="${EVA_BUILD_DIR:-build}/python" /usr/bin/python3 scripts/examples/replan_log.py --out "$OUT/python"

echo "eva demo: the EASA ablation (forest and gap suites, $JOBS jobs)" >&2
for suite in forest gap; do
  echo
  echo "## Ablation: datasets/ablation/$suite.yaml"
  "$EVA" ablate "datasets/ablation/$suite.yaml" --jobs "$JOBS" --keep-flights --plot \
    --out "$OUT/ablation_$suite" --force
done
echo "eva demo: results in $OUT (maps.jsonl, slice_*.png, reference_*/, fly/, replan/, replan_euroc/," \
     "python/, ablation_forest/ and ablation_gap/ with runs.csv, table.md, results.db and plots/)" >&2
