#!/bin/bash
# A large eva ablation as a Slurm job array: one shard per array task, then a
# merge. Each task flies every N-th flight of the grid (eva ablate --shard);
# a finished task can be resubmitted and resumes (finished flights are kept).
#
#   sbatch --array=1-32 scripts/slurm/ablate.sbatch datasets/ablation/forest.yaml out/forest 32 20
#   # when all tasks are done:
#   eva merge out/forest/shard-* --out out/forest/merged
#
# Arguments: SUITE OUT_DIR SHARDS [SEEDS]. Give --array=1-SHARDS.
#SBATCH --job-name=eva-ablate
#SBATCH --cpus-per-task=2
#SBATCH --mem=4G
#SBATCH --time=02:00:00
#SBATCH --output=eva-ablate-%A_%a.log
set -euo pipefail
SUITE=$1
OUT=$2
SHARDS=$3
SEEDS=${4:-}
EVA=${EVA:-build/cli/eva}
K=${SLURM_ARRAY_TASK_ID:?run as an array job: sbatch --array=1-$SHARDS}
mkdir -p "$OUT"
"$EVA" ablate "$SUITE" --shard "$K/$SHARDS" ${SEEDS:+--seeds "$SEEDS"} \
  --jobs "${SLURM_CPUS_PER_TASK:-1}" --out "$OUT/shard-$K"
