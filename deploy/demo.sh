#!/usr/bin/env bash
# The main job on one host: installs what is missing, builds, starts every mqa
# component as its own process (deploy/launch/local.yaml: sim, ur_driver,
# perception, graph_store, planner, qa), resets a seeded hard scene, asks one
# question of each type over DDS, prints each answer with its evidence and the
# pushes it took, and shuts everything down. Pictures go to out/demo/: one per step
# (the scene graph over the frame, with the push planned on it: out/demo/steps/) and
# out/demo/index.html (the questions, the answers and every step's picture).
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
rm -rf "$out/steps"
"$mqa" --domain-id $domain watch --out "$out/steps" --episode demo >"$out/watch.log" 2>&1 &
watcher=$!
stop() {
  kill -INT "$watcher" 2>/dev/null || true
  wait "$watcher" 2>/dev/null || true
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
rows=""
for q in "${questions[@]}"; do
  i=$((i + 1))
  echo "-- Q$i: $q"
  set +e
  answer=$("$mqa" --domain-id $domain ask "$q" --episode demo --max-steps 5 --timeout 300 \
    --watch 2>"$out/q$i.trace")
  rc=$?
  set -e
  cat "$out/q$i.trace"
  echo "answer: ${answer:-none}"
  [ $rc -eq 0 ] || failed=$((failed + 1))
  "$mqa" --domain-id $domain graph --format dot --timeout 5 >"$out/graph_q$i.dot" 2>/dev/null || true
  rows+="<tr><td>$q</td><td><b>${answer:-no answer}</b></td><td><pre>$(grep -E '^\(|^note|^EXIST|push' "$out/q$i.trace" | sed 's/</\&lt;/g')</pre></td></tr>"
done
sleep 1  # the last graph's picture
kill -INT "$watcher" 2>/dev/null || true
wait "$watcher" 2>/dev/null || true
{
  echo "<html><head><meta charset='utf-8'><title>mqa demo</title></head><body>"
  echo "<h1>mqa demo: hard scene, seed 7</h1><table border=1 cellpadding=4>"
  echo "<tr><th>question</th><th>answer</th><th>trace</th></tr>$rows</table><h2>Steps</h2>"
  for f in $(ls "$out/steps" 2>/dev/null | sort -t p -k3 -n); do
    echo "<figure style='display:inline-block'><img src='steps/$f' width=448><figcaption>$f</figcaption></figure>"
  done
  echo "</body></html>"
} >"$out/index.html"
echo "pictures: $out/steps/ (one per step), summary: $out/index.html; logs: $out/launch.log"
if [ $failed -eq 0 ]; then
  echo "every question answered"
else
  echo "$failed of ${#questions[@]} questions got no answer (see above and $out/launch.log)"
  exit 1
fi
