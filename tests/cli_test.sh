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
expect bad-push-args 2 "GX: expected an integer" -- "$mqa" push one 2 3
expect push-out-of-range 2 "GX: 4294967306 is out of range" -- "$mqa" push 4294967306 14 2
expect push-stop-extra 2 "--stop takes no cell" -- "$mqa" push --stop 1 2 3
expect bad-difficulty 2 "expected easy or hard" -- "$mqa" reset --difficulty medium
expect parse-ok 0 "SPATIAL_YESNO(pen,notebook)" -- "$mqa" parse "Is the notebook on top of a pen?"
expect parse-json 0 '"type":"COUNT"' -- "$mqa" parse "count the mice" --json
expect parse-unknown 1 "unknown object 'banana'" -- "$mqa" parse "Is there a banana?"
expect parse-usage 2 "usage: mqa parse" -- "$mqa" parse

# With a peer publishing every kind of message.
"$peer" all >/dev/null 2>&1 &
peer_pid=$!
trap 'kill -TERM $peer_pid 2>/dev/null; wait $peer_pid 2>/dev/null' EXIT
expect echo-question 0 'text="Is there a pen under the notebook?"' -- "$mqa" topic echo /mqa/question --count 1 --timeout 30
expect echo-image 0 "224x224 rgb8" -- "$mqa" topic echo rt/camera/color/image_raw --count 1 --timeout 30
expect hz 0 "average rate" -- "$mqa" topic hz rt/mqa/health --duration 3
expect list 0 "rt/mqa/scene_graph" -- "$mqa" topic list --wait 2
expect graph-json 0 '"category": "clock"' -- "$mqa" graph --timeout 30
expect graph-dot 0 "digraph scene_graph" -- "$mqa" graph --format dot --timeout 30

echo "cli_test: $passed passed, $failed failed"
[ "$failed" -eq 0 ]
