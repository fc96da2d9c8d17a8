#!/usr/bin/env bash
# mqa in containers, end to end (root, podman): builds the images (deploy/containers/build.sh,
# rootfs tarballs cached under build/containers/cache), then
#   1. deploy/containers/pod.yaml: every component in one pod (shared memory between them)
#      on a network of the test's own; a question from the host (UDP, multicast over the
#      bridge) and one from a container on the same network; each must come back status OK;
#   2. deploy/containers/pods-udp.yaml: one pod per component plus a discovery-server pod on
#      that network, UDP only; the same two questions (the host names the discovery server
#      by its IP, the container by its pod name);
# and tears everything down (trap), whatever happens.
#
#   sudo tests/containers/container_test.sh [--keep-going]
#
# Exit 0 pass, 1 fail, 77 skipped (not root, no podman/mmdebstrap, or, under ctest, not
# asked for: MQA_CONTAINER_TEST=1 runs it). The pods run on DDS domain MQA_CONTAINER_DOMAIN
# (default 87, not the files' 42, so a demo on this host is not joined).
# CONTAINERS_CONF defaults to deploy/containers/containers.conf (runc; see README).
set -euo pipefail

src=${MQA_SOURCE_DIR:-$(cd "$(dirname "$0")/../.." && pwd)}
bin=${MQA_BIN_DIR:-$src/build/bin}
domain=${MQA_CONTAINER_DOMAIN:-87}
question="Is there a key in the bin?"
work=$(mktemp -d /tmp/mqa-container-test.XXXXXX)
net=mqa-ctest-$$
t0=$(date +%s.%N)
now() { date +%s.%N; }
since() { awk -v a="$1" -v b="$(now)" 'BEGIN { printf "%.1f", b - a }'; }
say() { echo "container_test [$(since "$t0") s] $*"; }
skip() { echo "container_test: SKIPPED: $*"; exit 77; }
fail() { echo "container_test: FAIL: $*" >&2; exit 1; }

if [ "${MQA_UNDER_CTEST:-0}" = 1 ] && [ "${MQA_CONTAINER_TEST:-0}" != 1 ]; then
  skip "opt-in (builds images, ~1.5 GB of podman storage, minutes); MQA_CONTAINER_TEST=1 runs it"
fi
[ "$(id -u)" -eq 0 ] || skip "needs root"
for tool in podman mmdebstrap runc catatonit; do
  command -v "$tool" >/dev/null || [ -x "/usr/libexec/podman/$tool" ] ||
    skip "missing $tool (apt-get install podman mmdebstrap runc catatonit)"
done
[ -x "$bin/mqa" ] || fail "no $bin/mqa (build the tree first)"
export CONTAINERS_CONF=${CONTAINERS_CONF:-$src/deploy/containers/containers.conf}

# The pod files on this test's domain.
sed "s/value: \"42\"/value: \"$domain\"/" "$src/deploy/containers/pod.yaml" >"$work/pod.yaml"
sed "s/value: \"42\"/value: \"$domain\"/" "$src/deploy/containers/pods-udp.yaml" >"$work/pods-udp.yaml"

cleanup() {
  local rc=$?
  set +e
  say "teardown"
  for f in "$work/pod.yaml" "$work/pods-udp.yaml"; do
    podman kube down "$f" >/dev/null 2>&1
  done
  podman ps -a --filter label=mqa-ctest="$net" -q | xargs -r podman rm -f >/dev/null 2>&1
  podman network rm -f "$net" >/dev/null 2>&1
  if [ $rc -ne 0 ]; then
    echo "--- last logs"
    tail -n 40 "$work"/*.log 2>/dev/null
  fi
  rm -rf "$work"
  say "done, rc $rc"
}
trap cleanup EXIT
trap 'exit 1' INT TERM

# 1. images
say "1/5 images (deploy/containers/build.sh; log $work/build.log)"
t=$(now)
"$src/deploy/containers/build.sh" >"$work/build.log" 2>&1 || { cat "$work/build.log"; fail "build.sh"; }
grep -E '^(localhost/mqa|mqa-base)' "$work/build.log" || true
say "images ready in $(since "$t") s"

# The host asks with the mqa binary the images were built from (build.sh's stripped copy of
# build/bin/mqa, the one in localhost/mqa-cli), not build/bin/mqa, which may be rebuilt
# while the test runs.
host_cli=${MQA_CONTAINER_WORK:-$src/build/containers}/stripped/mqa
[ -x "$host_cli" ] || fail "no $host_cli after build.sh"
host_mqa() { MQA_DOMAIN_ID=$domain "$host_cli" "$@"; }
container_mqa() {  # container_mqa NETWORK [ENV...] -- ARGS: the mqa CLI image, one shot
  local network=$1; shift
  local env=(-e "MQA_DOMAIN_ID=$domain")
  while [ "$1" != -- ]; do env+=(-e "$1"); shift; done
  shift
  podman run --rm --network "$network" --label mqa-ctest="$net" "${env[@]}" localhost/mqa-cli mqa "$@"
}
# wait_ready WHAT CMD...: until CMD (a `mqa graph`) succeeds: the whole pipeline is up
# once a scene graph exists (sim -> perception -> graph store).
wait_ready() {
  local what=$1; shift
  local t=$(now) deadline=$(( $(date +%s) + 180 ))
  until "$@" graph --timeout 10 >"$work/graph.json" 2>"$work/graph.err" & wait $!; do
    [ "$(date +%s)" -lt $deadline ] || { cat "$work/graph.err"; fail "$what: no scene graph within 180 s"; }
  done
  say "$what: first scene graph $(since "$t") s after the pods started"
}
# ask WHO CMD...: ask the question; status OK or fail
ask() {
  local who=$1; shift
  local t=$(now) out
  # in the background: a signal to this script is handled at once, not after the ask
  "$@" ask "$question" --max-steps 2 --timeout 240 --json >"$work/ask.out" 2>"$work/ask.err" &
  if ! wait $!; then
    cat "$work/ask.err" "$work/ask.out"; fail "$who: mqa ask failed"
  fi
  out=$(cat "$work/ask.out")
  grep -q '"status": "OK"' <<<"$out" || { echo "$out"; fail "$who: answer not OK"; }
  say "$who: answered in $(since "$t") s: $(grep -o '"answer": *"[^"]*"' <<<"$out" || echo "$out")"
}

# 2. one pod, every component
say "2/5 one pod (pod.yaml, network $net)"
podman network create "$net" >/dev/null
t=$(now)
podman kube play --network "$net" "$work/pod.yaml" >"$work/play1.log" 2>&1 ||
  { cat "$work/play1.log"; fail "kube play pod.yaml"; }
say "pod mqa started in $(since "$t") s: $(podman ps --filter pod=mqa --format '{{.Names}}' | tr '\n' ' ')"
wait_ready "one pod" host_mqa
say "one pod: Fast DDS shared-memory files in the pod's /dev/shm: $(podman exec mqa-qa ls /dev/shm | grep -c fastrtps || true)"
ask "one pod, from the host" host_mqa
ask "one pod, from a container (bridge, UDP)" container_mqa "$net" --
t=$(now)
podman kube down "$work/pod.yaml" >/dev/null
say "pod mqa stopped and removed in $(since "$t") s"

# 3. one pod per component, UDP only, discovery server
say "3/5 one pod per component, UDP + discovery server (pods-udp.yaml, network $net)"
t=$(now)
podman kube play --network "$net" "$work/pods-udp.yaml" >"$work/play2.log" 2>&1 ||
  { cat "$work/play2.log"; fail "kube play pods-udp.yaml"; }
say "pods started in $(since "$t") s: $(podman pod ps --filter label=app=mqa --format '{{.Name}}' | tr '\n' ' ')"
ds_ip=$(podman inspect --format "{{(index .NetworkSettings.Networks \"$net\").IPAddress}}" \
  "$(podman pod inspect --format '{{.InfraContainerID}}' mqa-discovery)")
[ -n "$ds_ip" ] || fail "no IP for the discovery server pod"
host_udp() { MQA_DDS_TRANSPORT=udp MQA_DISCOVERY_SERVER=$ds_ip:11811 host_mqa "$@"; }
wait_ready "per-component pods" host_udp
ask "per-component pods, from the host (discovery server $ds_ip:11811)" host_udp
ask "per-component pods, from a container (discovery server mqa-discovery:11811)" \
  container_mqa "$net" MQA_DDS_TRANSPORT=udp MQA_DISCOVERY_SERVER=mqa-discovery:11811 --

# 4. stop: every container must stop on SIGTERM within the grace period
say "4/5 stop"
t=$(now)
podman kube down "$work/pods-udp.yaml" >/dev/null
say "pods stopped and removed in $(since "$t") s"
say "5/5 PASS in $(since "$t0") s"
