#!/usr/bin/env bash
# The learned perception's command lines as a user meets them, on a tiny toy-test
# dataset (seconds): train a tiny model, evaluate it (JSON and pictures), run it on
# one image pair, tune its grouping, bench it; and the errors: no data, a missing model, a corrupt
# model, a depth image of the wrong kind.
set -uo pipefail
mqa=${MQA_BIN_DIR:?}/mqa
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
source "$(dirname "$0")/expect.sh"

expect dataset 0 "episodes in" -- "$mqa" dataset generate --backend toy-test --split train \
  --difficulty easy --scenes 3 --questions-per-scene 1 --seed 5 --out "$work/data" --no-progress
expect train 0 "best epoch" -- "$mqa" train perception --data "$work/data" --seed 1 \
  --out "$work/tiny.pt" --epochs 2 --channels 4 --batch 2 --val-fraction 0.34
check model-written test -s "$work/tiny.pt"
check curve-written test -s "$work/tiny.pt.curve.png"
check checkpoint-written test -s "$work/tiny.pt.ckpt/state.json"
expect train-resumes 0 "resuming from" -- "$mqa" train perception --data "$work/data" --seed 1 \
  --out "$work/tiny.pt" --epochs 2 --channels 4 --batch 2 --val-fraction 0.34
expect eval 0 "category accuracy" -- "$mqa" eval perception --data "$work/data" \
  --model "$work/tiny.pt" --json "$work/eval.json" --out "$work/eval" --overlays 2 --quiet
# The relief channel: a 4-channel model starts a 5-channel one, which evaluates as any other; the
# other way round is refused, naming --init, as bad usage.
expect train-relief 0 "2 widened to the relief" -- "$mqa" train perception --data "$work/data" \
  --seed 1 --out "$work/relief.pt" --epochs 1 --channels 4 --batch 2 --val-fraction 0.34 \
  --init "$work/tiny.pt" --relief
expect eval-relief 0 "category accuracy" -- "$mqa" eval perception --data "$work/data" \
  --model "$work/relief.pt" --quiet
expect train-relief-into-four 2 "--init" -- "$mqa" train perception --data "$work/data" \
  --seed 1 --out "$work/x.pt" --epochs 1 --channels 4 --batch 2 --val-fraction 0.34 \
  --init "$work/relief.pt"
check eval-json grep -q '"recall_seen"' "$work/eval.json"
check eval-confusion test -s "$work/eval/confusion_easy.png"
check eval-overlay compgen -G "$work/eval/overlay_easy_000_*.png"
# Every seen object that is not matched is counted once among the misses (merged, loose, absent);
# those of them with a centre peak are no more than the misses, and the share of their pixels
# labelled their own category, and of the centred ones' pixels whose offsets point at their own
# peak, are shares.
"$mqa" eval perception --data "$work/data" --model "$work/tiny.pt" --quiet > "$work/eval.txt" 2>&1
check eval-misses-add-up bash -c "awk '/^  category +objects/{t=1; next} t && NF==12 {n++; m = \$7 + \$8 + \$9; d = \$3 * (1 - \$4) - m; if (d > 0.5 || d < -0.5 || \$10 > m || \$11 < 0 || \$11 > 1 || \$12 < 0 || \$12 > 1) bad++} END {exit !(n > 0 && bad == 0)}' '$work/eval.txt'"
frame_dir=$(ls -d "$work"/data/episodes/*/ | head -1)
expect perceive 0 "detections:" -- "$mqa" perceive --rgb "$frame_dir/rgb_0.png" \
  --depth "$frame_dir/depth_0.png" --model "$work/tiny.pt" --out "$work/perceive"
# The JSON has its detections list and the mask encoding; a tiny 2-epoch model may find nothing
# on this frame (what it finds when trained is perception_trainer_test's business), but every
# detection it writes carries its run-length mask.
check perceive-json grep -q '"mask_encoding": "run lengths' "$work/perceive/detections.json"
check perceive-detections-have-masks bash -c \
  "grep -q '\"detections\": \[\]' '$work/perceive/detections.json' || grep -q '\"mask_runs\"' '$work/perceive/detections.json'"
check perceive-overlay test -s "$work/perceive/overlay.png"
expect tune 0 "best grouping written to $work/tuned.pt" -- "$mqa" tune perception \
  --data "$work/data" --model "$work/tiny.pt" --out "$work/tuned.pt"
check tuned-written test -s "$work/tuned.pt"
# A fixed centre threshold (what a QA validation chose): every row of the grid has it.
"$mqa" tune perception --data "$work/data" --model "$work/tiny.pt" --out "$work/fixed.pt" \
  --centre-thresholds 0.25 > "$work/fixed.txt" 2>&1
check tune-fixed-threshold bash -c "awk '/^centre_threshold/{t=1; next} /^minimum|^shape/{t=0} t && NF==10 {n++; if (\$1 != \"0.25\") bad++} END {exit !(n > 0 && bad == 0)}' '$work/fixed.txt'"
# A fixed minimum score (the grid's fourth column): every row has it.
"$mqa" tune perception --data "$work/data" --model "$work/tiny.pt" --out "$work/scored.pt" \
  --centre-thresholds 0.25 --min-scores 0.3 > "$work/scored.txt" 2>&1
check tune-fixed-min-score bash -c "awk '/^centre_threshold/{t=1; next} /^minimum|^shape/{t=0} t && NF==10 {n++; if (\$4 != \"0.30\") bad++} END {exit !(n > 0 && bad == 0)}' '$work/scored.txt'"
# Class islands (the grid's sixth to eighth columns): every row has the one size asked for, and
# an out-of-range level is refused.
"$mqa" tune perception --data "$work/data" --model "$work/tiny.pt" --out "$work/islands.pt" \
  --centre-thresholds 0.25 --island-min-areas 30 --island-min-centres 0.2 \
  --island-min-semantics 0.7 > "$work/islands.txt" 2>&1
check tune-fixed-islands bash -c "awk '/^centre_threshold/{t=1; next} /^minimum|^shape/{t=0} t && NF==10 {n++; if (\$6 != \"30\" || \$7 != \"0.20\" || \$8 != \"0.70\") bad++} END {exit !(n > 0 && bad == 0)}' '$work/islands.txt'"
check tune-islands-in-the-model bash -c "grep -a -q '\"island_min_px\":30' '$work/islands.pt'"
# Test-time views: tuned over 2, the count travels in the file, and a later tuning keeps it.
expect tune-views 0 "tuned over 2 test-time view(s)" -- "$mqa" tune perception \
  --data "$work/data" --model "$work/tiny.pt" --out "$work/views.pt" --centre-thresholds 0.25 \
  --symmetries 2
check tune-views-in-the-model bash -c "grep -a -q '\"symmetries\":2' '$work/views.pt'"
expect tune-views-kept 0 "tuned over 2 test-time view(s)" -- "$mqa" tune perception \
  --data "$work/data" --model "$work/views.pt" --out "$work/views2.pt" --centre-thresholds 0.25
expect tune-island-out-of-range 2 "--island-min-semantics" -- "$mqa" tune perception \
  --data "$work/data" --model "$work/tiny.pt" --out "$work/x.pt" --island-min-semantics 1.5
# The semantic bias stage (levels per category): it runs, and a level out of range is refused.
expect tune-semantic-bias 0 "best grouping written to $work/biased.pt" -- "$mqa" tune perception \
  --data "$work/data" --model "$work/tiny.pt" --out "$work/biased.pt" --centre-thresholds 0.25 \
  --semantic-biases 0,1,2
expect tune-semantic-bias-out-of-range 2 "--semantic-biases" -- "$mqa" tune perception \
  --data "$work/data" --model "$work/tiny.pt" --out "$work/x.pt" --semantic-biases 0,11
expect tune-min-score-out-of-range 2 "--min-scores" -- "$mqa" tune perception \
  --data "$work/data" --model "$work/tiny.pt" --out "$work/x.pt" --min-scores 1.5
expect tune-threshold-out-of-range 2 "--centre-thresholds" -- "$mqa" tune perception \
  --data "$work/data" --model "$work/tiny.pt" --out "$work/x.pt" --centre-thresholds 0.3,1.5
expect bench 0 "threads 2: network" -- "$mqa" bench perception --model "$work/tiny.pt" --quick
expect bench-views 0 "4 test-time view(s)" -- "$mqa" bench perception --model "$work/tiny.pt" --quick --symmetries 4
expect bench-bad-views 2 "--symmetries" -- "$mqa" bench perception --model "$work/tiny.pt" --quick --symmetries 3

expect train-no-data 2 "--data is required" -- "$mqa" train perception --seed 1 --out "$work/x.pt"
# Bad input files (a missing dataset or model, a corrupt model, the wrong image) are bad usage:
# exit 2, as the README's exit-code table says.
expect train-missing-dir 2 "manifest" -- "$mqa" train perception --data "$work/nope" --seed 1 \
  --out "$work/x.pt"
expect eval-missing-model 2 "model file '$work/missing.pt' not found" -- "$mqa" eval perception \
  --data "$work/data" --model "$work/missing.pt"
echo "not a model" > "$work/corrupt.pt"
expect perceive-corrupt-model 2 "cannot load model file '$work/corrupt.pt'" -- "$mqa" perceive \
  --rgb "$frame_dir/rgb_0.png" --depth "$frame_dir/depth_0.png" --model "$work/corrupt.pt" \
  --out "$work/p2"
expect perceive-colour-as-depth 2 "is not a one-channel 16-bit or 32-bit float image" -- "$mqa" \
  perceive --rgb "$frame_dir/rgb_0.png" --depth "$frame_dir/rgb_0.png" --model "$work/tiny.pt" \
  --out "$work/p3"

echo "perception_cli_test: $passed passed, $failed failed"
[ "$failed" -eq 0 ]
