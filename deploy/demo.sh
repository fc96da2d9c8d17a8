#!/usr/bin/env bash
# The main job on one host: installs what is missing, builds, starts every mqa
# component as its own process (deploy/launch/local.yaml: sim, ur_driver,
# perception, graph_store, planner, qa), resets a seeded hard scene, asks one
# question of each type over DDS, prints each answer with its evidence and the
# pushes it took, and shuts everything down. Logs and graphs go to out/demo/.
#
#   ./deploy/demo.sh ["QUESTION" ...]     (default: one question of each type)
#
# Exit 0 only if every question got an answer (an ERROR answer counts as failure).
set -euo pipefail
cd "$(dirname "$0")/.."
domain=42   # deploy/launch/local.yaml's domain_id
out=out/demo
mkdir -p "$out"
if [ $# -gt 0 ]; then
  questions=("$@")
else
  questions=("Is there a key in the bin?" "How many pens are in the bin?"
             "Is there a pen under the notebook?" "What is under the clock?")
fi

echo "== 1/5 dependencies"
./deploy/install-deps.sh

echo "== 2/5 build"
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
cmake --build build -j "$(nproc)"
mqa=build/bin/mqa

echo "== 3/5 start the components (log: $out/launch.log)"
"$mqa" launch deploy/launch/local.yaml >"$out/launch.log" 2>&1 &
launcher=$!
stop() {
  kill -INT "$launcher" 2>/dev/null || true
  wait "$launcher" 2>/dev/null || true
}
trap stop EXIT

echo "== 4/5 a seeded hard scene (seed 7)"
"$mqa" --domain-id $domain reset --seed 7 --difficulty hard --episode demo --timeout 120
"$mqa" sim snapshot --seed 7 --difficulty hard --out "$out/snapshot" >/dev/null \
  && echo "pictures of the scene: $out/snapshot/{rgb,depth,instances}.png"

echo "== 5/5 questions"
failed=0
i=0
for q in "${questions[@]}"; do
  i=$((i + 1))
  echo "-- Q$i: $q"
  set +e
  "$mqa" --domain-id $domain ask "$q" --episode demo --max-steps 5 --timeout 300 --watch
  rc=$?
  set -e
  [ $rc -eq 0 ] || failed=$((failed + 1))
  "$mqa" --domain-id $domain graph --format dot --timeout 5 >"$out/graph_q$i.dot" 2>/dev/null || true
done
echo "scene graphs after each question: $out/graph_q*.dot; component logs: $out/launch.log"
if [ $failed -eq 0 ]; then
  echo "every question answered"
else
  echo "$failed of ${#questions[@]} questions got no answer (see above and $out/launch.log)"
  exit 1
fi
