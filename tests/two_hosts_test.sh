#!/usr/bin/env bash
# Two "hosts" on one machine: two network namespaces joined by a veth pair
# (addresses exist only inside the namespaces this test creates, removed at the
# end). A question asked in B is answered by a peer in A, once with multicast
# discovery and once through a Fast DDS Discovery Server in A. UDP only: the
# namespaces share /dev/shm, and shared memory would bypass the link under test.
# Needs root (CI runs as root); it fails rather than skips without it.
set -euo pipefail

bin_dir=${MQA_BIN_DIR:?}
test_bin_dir=${MQA_TEST_BIN_DIR:?}
id=$$
ns_a=mqa_a_$id ns_b=mqa_b_$id
veth_a=mqa${id}a veth_b=mqa${id}b
addr_a=10.213.$((id % 200)).1 addr_b=10.213.$((id % 200)).2
pids=()

cleanup() {
  for p in "${pids[@]}"; do kill -TERM "$p" 2>/dev/null || true; done
  for p in "${pids[@]}"; do wait "$p" 2>/dev/null || true; done
  ip netns del "$ns_a" 2>/dev/null || true
  ip netns del "$ns_b" 2>/dev/null || true
}
trap cleanup EXIT

if [ "$(id -u)" != 0 ]; then echo "two_hosts_test: needs root for ip netns"; exit 1; fi

# The two hosts and the wire between them.
ip netns add "$ns_a"
ip netns add "$ns_b"
ip link add "$veth_a" type veth peer name "$veth_b"
ip link set "$veth_a" netns "$ns_a"
ip link set "$veth_b" netns "$ns_b"
for side in a b; do
  ns_var=ns_$side veth_var=veth_$side addr_var=addr_$side
  ns=${!ns_var} veth=${!veth_var} addr=${!addr_var}
  ip -n "$ns" link set lo up
  ip -n "$ns" addr add "$addr/24" dev "$veth"
  ip -n "$ns" link set "$veth" up multicast on
  ip -n "$ns" route add 224.0.0.0/4 dev "$veth"
done

export MQA_DDS_TRANSPORT=udp MQA_DOMAIN_ID=74

ask_across() {
  local label=$1
  ip netns exec "$ns_a" "$test_bin_dir/dds_peer" answer &
  local peer=$!
  pids+=("$peer")
  local out
  if ! out=$(ip netns exec "$ns_b" "$bin_dir/mqa" ask "Is there a key in the bin?" --timeout 30); then
    echo "FAIL ($label): no answer across the veth"
    exit 1
  fi
  if [ "$out" != "peer:Is there a key in the bin?" ]; then
    echo "FAIL ($label): unexpected answer '$out'"
    exit 1
  fi
  kill -TERM "$peer"
  wait "$peer" || true
  echo "ok ($label): $out"
}

# 1. Multicast (SIMPLE) discovery.
ask_across multicast

# 2. Discovery Server in host A; both sides are its clients.
ip netns exec "$ns_a" fast-discovery-server -i 0 -l "$addr_a" -p 11811 >/dev/null &
pids+=("$!")
export MQA_DISCOVERY_SERVER=$addr_a:11811
ask_across discovery-server
echo "two_hosts_test: 2 passed, 0 failed"
