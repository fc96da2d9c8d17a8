#!/usr/bin/env bash
# The mqa CLI as a user meets it: bad input gets a clear error and a non-zero
# exit; with a publisher running, topic list/echo/hz show it. Own DDS domain.
set -uo pipefail
mqa=${MQA_BIN_DIR:?}/mqa
peer=${MQA_TEST_BIN_DIR:?}/dds_peer
export MQA_DOMAIN_ID=77
source "$(dirname "$0")/expect.sh"

expect empty-question 2 "the question is empty" -- "$mqa" ask ""
expect blank-question 2 "the question is empty" -- "$mqa" ask "   "
expect no-qa-service 3 "no QA service subscribes to rt/mqa/question" -- "$mqa" ask "Is there a key in the bin?" --timeout 1
expect bad-timeout 2 "--timeout" -- "$mqa" ask "Is there a key?" --timeout soon
expect unknown-topic 2 "unknown topic '/no/such/topic'" -- "$mqa" topic echo /no/such/topic
expect unknown-command 2 "unknown command" -- "$mqa" frobnicate
expect unknown-option 2 "unknown option '--colour'" -- "$mqa" graph --colour
expect no-graph 3 "no scene graph" -- "$mqa" graph --timeout 0.5
expect no-driver 3 "no robot driver" -- "$mqa" push 1 2 3 --timeout 0.5
expect bench-episode-no-system 3 "no simulation or QA service" -- "$mqa" bench episode --timeout 1
expect bench-episode-bad-launch 2 "--launch" -- "$mqa" bench episode --launch /nonexistent/launch.yaml
expect bench-episode-bad-difficulty 2 "--difficulty" -- "$mqa" bench episode --difficulty medium
expect eval-perception-no-data 2 "/nonexistent/manifest.json" -- "$mqa" eval perception --data /nonexistent
expect bench-perception-no-model 2 "'/nonexistent.pt' not found" -- "$mqa" bench perception --model /nonexistent.pt
expect train-perception-no-data 2 "/nonexistent/manifest.json" -- "$mqa" train perception --data /nonexistent --seed 1 --out /tmp/mqa_cli_test_unused.pt
expect train-relations-no-data 2 "/nonexistent/manifest.json" -- "$mqa" train relations --data /nonexistent --seed 1 --out /tmp/mqa_cli_test_unused.forest
expect eval-graph-missing-relation-model 2 "/nonexistent.forest: cannot read the relation model" -- "$mqa" eval graph --data /nonexistent --relations learned --relation-model /nonexistent.forest
# eval qa --over-dds: its options, and no system on the domain.
toy=$(mktemp -d)
trap 'rm -rf "$toy"' EXIT
"$mqa" dataset generate --backend toy-test --split test --difficulty easy --scenes 1 \
  --questions-per-scene 1 --seed 3 --out "$toy/data" --no-progress >/dev/null 2>&1
expect eval-over-dds-no-system 3 "no simulation or QA service on domain 77 within 1 s" -- \
  "$mqa" eval qa --data "$toy/data" --over-dds --timeout 1
expect eval-over-dds-bad-launch 2 "--launch: /nonexistent/launch.yaml" -- \
  "$mqa" eval qa --data "$toy/data" --over-dds --launch /nonexistent/launch.yaml
expect eval-launch-needs-over-dds 2 "--launch requires --over-dds" -- \
  "$mqa" eval qa --data "$toy/data" --launch deploy/launch/local.yaml
expect eval-over-dds-excludes-planner 2 "--planner excludes --over-dds" -- \
  "$mqa" eval qa --data "$toy/data" --over-dds --planner graph
# eval qa measures the graph store as shipped: its relations and threshold are
# deploy/graph_store.yaml's (the CLI's defaults must follow that file when it changes).
store=${MQA_SOURCE_DIR:?}/deploy/graph_store.yaml
shipped_relations=$(awk '$1 == "relations:" { print $2 }' "$store")
shipped_threshold=$(awk '$1 == "relation_threshold:" { print $2 }' "$store")
expect eval-qa-shipped-relations 0 "relations $shipped_relations (threshold $shipped_threshold)" -- \
  "$mqa" eval qa --data "$toy/data" --quiet
# --relation-threshold -1 asks for the forest file's own threshold; over DDS the graph store
# applies its own relations, so the relation options are refused there.
forest_threshold=$(grep -o '"threshold": [0-9.]*' "${MQA_SOURCE_DIR:?}/deploy/models/relations.json" |
  head -1 | awk '{ print $2 }')
expect eval-qa-forest-threshold 0 "relations learned (threshold $forest_threshold)" -- \
  "$mqa" eval qa --data "$toy/data" --quiet --relation-threshold -1
expect eval-over-dds-excludes-relation-threshold 2 "--relation-threshold excludes --over-dds" -- \
  "$mqa" eval qa --data "$toy/data" --over-dds --relation-threshold 0.3
expect eval-over-dds-excludes-threads 2 "--threads excludes --over-dds" -- \
  "$mqa" eval qa --data "$toy/data" --over-dds --threads 2
expect eval-over-dds-excludes-relation-model 2 "--relation-model excludes --over-dds" -- \
  "$mqa" eval qa --data "$toy/data" --over-dds --relation-model deploy/models/relations.forest
# bench graph --data times the update on recorded frames, the shipped relations first; a
# missing dataset fails before the benchmarks run.
expect bench-graph-recorded-frames 0 "| $toy/data (easy) | $shipped_relations |" -- \
  "$mqa" bench graph --quick --data "$toy/data"
expect bench-graph-no-dataset 2 "--data: no dataset at '/nonexistent'" -- \
  "$mqa" bench graph --data /nonexistent
# An interrupted split resumes: only the unfinished scene's episodes are written again.
"$mqa" dataset generate --backend toy-test --split test --difficulty easy --scenes 3 \
  --questions-per-scene 2 --seed 3 --out "$toy/resume" --no-progress >/dev/null 2>&1
rm "$toy/resume/scenes/s000001.json"
expect dataset-resume-counts 0 "6 episodes in $toy/resume (2 written now)" -- \
  "$mqa" dataset generate --backend toy-test --split test --difficulty easy --scenes 3 \
  --questions-per-scene 2 --seed 3 --out "$toy/resume" --no-progress
expect bad-push-args 2 "GX: Value one not in range 0 to 27" -- "$mqa" push one 2 3
# Issue 8: 4294967306 used to be accepted and wrapped to cell 10.
expect push-out-of-range 2 "GX: Value 4294967306 not in range 0 to 27" -- "$mqa" push 4294967306 14 2
expect push-dir-out-of-range 2 "DIR: Value 8 not in range 0 to 7" -- "$mqa" push 1 2 8
expect push-missing-dir 2 "expected GX GY DIR" -- "$mqa" push 1 2
expect push-extra 2 "not expected: 4" -- "$mqa" push 1 2 3 4
expect push-stop-extra 2 "--stop takes no cell" -- "$mqa" push --stop 1 2 3
expect bad-difficulty 2 "--difficulty: medium not in {easy,hard}" -- "$mqa" reset --difficulty medium
expect bad-domain 2 "--domain-id: Value 300 not in range" -- "$mqa" --domain-id 300 reset
expect parse-ok 0 "SPATIAL_YESNO(pen,notebook)" -- "$mqa" parse "Is the notebook on top of a pen?"
expect parse-json 0 '"type":"COUNT"' -- "$mqa" parse "count the mice" --json
expect parse-unknown 1 "unknown object 'banana'" -- "$mqa" parse "Is there a banana?"
expect parse-usage 2 "QUESTION is required" -- "$mqa" parse

# Every subcommand: --help prints its usage (exit 0) and an unknown option is a usage error
# (exit 2) naming it. The list must hold every command word of `mqa --help`.
commands=("topic" "topic list" "topic echo" "topic hz" "ask" "parse" "graph" "graph episodes"
  "reset" "push" "launch" "bench" "bench dds" "bench sim" "bench graph" "bench perception"
  "bench planner" "bench episode" "sim" "sim snapshot" "sim push" "dataset" "dataset generate"
  "dataset stats" "dataset show" "dataset bench" "eval" "eval qa" "eval graph" "eval all" "eval perception"
  "eval planner" "train" "train perception" "train planner" "train relations" "perceive" "tune"
  "tune perception" "watch")
groups=" bench sim train tune "  # command words that only lead to a subcommand
expect help 0 "usage: mqa" -- "$mqa" --help
for word in $("$mqa" --help | awk 'NR > 1 { print $1 }' | sort -u); do
  found=0
  for c in "${commands[@]}"; do [ "${c%% *}" = "$word" ] && found=1; done
  check "help-list-has-$word" [ "$found" -eq 1 ]
done
for c in "${commands[@]}"; do
  read -ra words <<<"$c"
  expect "help-${c// /-}" 0 "[Uu]sage" -- "$mqa" "${words[@]}" --help
  [[ "$groups" == *" $c "* ]] && continue
  expect "unknown-option-${c// /-}" 2 "no-such-option" -- "$mqa" "${words[@]}" --no-such-option
done

# With a peer publishing every kind of message.
"$peer" all >/dev/null 2>&1 &
peer_pid=$!
trap 'kill -TERM $peer_pid 2>/dev/null; wait $peer_pid 2>/dev/null; rm -rf "$toy"' EXIT
expect echo-question 0 'text="Is there a pen under the notebook?"' -- "$mqa" topic echo /mqa/question --count 1 --timeout 30
expect echo-image 0 "224x224 rgb8" -- "$mqa" topic echo rt/camera/color/image_raw --count 1 --timeout 30
expect hz 0 "average rate" -- "$mqa" topic hz rt/mqa/health --duration 3
expect list 0 "rt/mqa/scene_graph" -- "$mqa" topic list --wait 2
expect graph-json 0 '"category": "clock"' -- "$mqa" graph --timeout 30
expect graph-dot 0 "digraph scene_graph" -- "$mqa" graph --format dot --timeout 30

echo "cli_test: $passed passed, $failed failed"
[ "$failed" -eq 0 ]
