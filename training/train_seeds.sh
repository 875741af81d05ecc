#!/usr/bin/env bash
# The multi-seed study of docs/results.md: trains seeds 0..N-1 of a config (two at a time: one per
# core, each with one torch thread and its own native vector env), then evaluates them and the
# baselines with rliable statistics.
#
#   bash training/train_seeds.sh                       # training/configs/ppo.toml, 5 seeds, runs/ppo-v2
#   SEEDS=3 OUT=runs/try CONFIG=training/configs/ppo.toml bash training/train_seeds.sh --set total_timesteps=1000000
#   CONFIG=training/configs/bc.toml ENSEMBLE=3 OUT=runs/bc-ens bash training/train_seeds.sh
#
# Extra arguments go to every train.py call. Outputs: $OUT/seed-K/ (train.py's outputs) and
# $OUT/stats/ (training/evaluate_seeds.py: stats.md, stats.json, figures). With ENSEMBLE=M each seed
# K is an ensemble of M models (training/make_ensemble.py) trained with the train.py seeds
# K·M … K·M + M − 1 in $OUT/seed-K/member-J/, and evaluated as one policy ($OUT/seed-K/ensemble.json).
set -euo pipefail
cd "$(dirname "$0")/.."
CONFIG=${CONFIG:-training/configs/ppo.toml}
SEEDS=${SEEDS:-5}
OUT=${OUT:-runs/ppo-v2}
JOBS=${JOBS:-2}
PY=${PY:-python3}
ENSEMBLE=${ENSEMBLE:-0}
mkdir -p "$OUT"
train() {  # train.py seed, output folder
  while [ "$(jobs -rp | wc -l)" -ge "$JOBS" ]; do sleep 5; done
  echo "train.py seed $1 -> $2" >&2
  mkdir -p "$(dirname "$2")"
  "$PY" training/train.py --config "$CONFIG" --set seed="$1" --out "$2" --quiet "${EXTRA[@]}" > "$2.log" 2>&1 &
}
EXTRA=("$@")
for ((s = 0; s < SEEDS; s++)); do
  if [ "$ENSEMBLE" -gt 0 ]; then
    for ((j = 0; j < ENSEMBLE; j++)); do train $((s * ENSEMBLE + j)) "$OUT/seed-$s/member-$j"; done
  else
    train "$s" "$OUT/seed-$s"
  fi
done
wait
if [ "$ENSEMBLE" -gt 0 ]; then
  for ((s = 0; s < SEEDS; s++)); do "$PY" training/make_ensemble.py "$OUT/seed-$s"/member-*/ --out "$OUT/seed-$s"; done
  "$PY" training/evaluate_seeds.py "$OUT"/seed-* --model-file ensemble.json --out "$OUT/stats"
else
  "$PY" training/evaluate_seeds.py "$OUT"/seed-* --out "$OUT/stats"
fi
