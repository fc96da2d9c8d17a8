#!/usr/bin/env bash
# The main job on one host: installs what is missing, builds, starts the mqa
# components (deploy/launch/demo.yaml), resets a seeded scene, pushes once,
# asks a question and prints the answer. Pictures go to out/demo/.
#
#   ./deploy/demo.sh ["QUESTION"]       (default: "Is there a key in the bin?")
#
# This wave ships the simulation, the robot and its driver; the perception,
# graph store, planner and QA service come next. Until the QA service exists
# the question times out with a clear message, and the demo says so.
set -euo pipefail
cd "$(dirname "$0")/.."
question=${1:-"Is there a key in the bin?"}
domain=42   # deploy/launch/demo.yaml's domain_id
out=out/demo
mkdir -p "$out"

echo "== 1/6 dependencies"
./deploy/install-deps.sh

echo "== 2/6 build"
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
cmake --build build -j "$(nproc)"
mqa=build/bin/mqa

echo "== 3/6 start the components (log: $out/launch.log)"
"$mqa" launch deploy/launch/demo.yaml >"$out/launch.log" 2>&1 &
launcher=$!
stop() {
  kill -INT "$launcher" 2>/dev/null || true
  wait "$launcher" 2>/dev/null || true
}
trap stop EXIT
sleep 2
"$mqa" --domain-id $domain topic list --wait 2 || true

echo "== 4/6 a seeded scene, then one push through the driver"
"$mqa" --domain-id $domain reset --seed 7 --difficulty hard --episode demo --timeout 120
"$mqa" sim snapshot --seed 7 --difficulty hard --out "$out/snapshot" >/dev/null \
  && echo "pictures of the scene: $out/snapshot/{rgb,depth,instances}.png"
"$mqa" --domain-id $domain push 10 14 0 --episode demo --step 1 --timeout 120 || true
"$mqa" sim push --seed 7 --difficulty hard --x 10 --y 14 --dir 0 --out "$out/push" >/dev/null \
  && echo "before/after pictures of that push: $out/push/"

echo "== 5/6 ask: \"$question\""
set +e
"$mqa" --domain-id $domain ask "$question" --timeout 10
rc=$?
set -e

echo "== 6/6 result"
if [ $rc -eq 0 ]; then
  echo "answered (above)"
elif [ $rc -eq 3 ]; then
  echo "no answer: the QA service is not part of this release yet."
  echo "Running now: simulation (Simbody + OSMesa camera) and UR driver; missing: perception,"
  echo "graph store, GRU planner, QA service (the next wave of issues)."
else
  echo "the QA service answered with an error (above)"
fi
