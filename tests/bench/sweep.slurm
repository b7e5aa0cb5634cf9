#!/usr/bin/env bash
# The paper's table as a Slurm job array: each array task runs one shard of the sweep
# (scenario x setting x seed) and writes its JSON lines; `asymov bench merge` combines them.
#
#   sbatch --array=1-16 tests/bench/sweep.slurm            # 16 shards
#   ./build/release/app/asymov bench merge out/sweep/shard-*.jsonl
#
# Any shard count works: the runs are dealt round-robin, so shards take about the same time.
# A killed shard keeps the runs it finished (its file is rewritten after every run); merge
# says how many runs of the sweep are in no file.
#SBATCH --job-name=asymov-paper
#SBATCH --cpus-per-task=1
#SBATCH --mem=1G
#SBATCH --time=02:00:00
#SBATCH --output=out/sweep/slurm-%A_%a.log
set -euo pipefail
n=${SLURM_ARRAY_TASK_COUNT:?run with sbatch --array=1-N}
i=${SLURM_ARRAY_TASK_ID:?}
mkdir -p out/sweep
./build/release/app/asymov bench paper --runs "${RUNS:-10}" --time-limit "${LIMIT:-120}" \
  --shard "$i/$n" --jsonl "out/sweep/shard-$i.jsonl"
