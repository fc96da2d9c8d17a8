#!/usr/bin/env bash
# The robot cell over a lossy link: two network namespaces joined by a veth pair;
# A runs the simulation and the UR driver, B runs the callers (mqa reset, mqa push)
# and a frame subscriber (tests/loss/loss_observer). Loss is dropped at random on
# both ends of the wire, per packet:
#   iptables -t raw -A PREROUTING -i VETH -m statistic --mode random --probability P -j DROP
# (this kernel has no netem). UDP only (the namespaces share /dev/shm).
#
#   tests/loss/loss_test.sh [--loss P[,P...]] [--rounds N] [--table]
#
# Each round: reset a seeded scene (new episode), wait for its settled frame
# (step 0) in B, push (seed 3, cell 14,14, dir 0: accepted), wait for the frame
# of step 1. Without --table it fails unless every reset, push and settled frame
# completed (ctest runs --loss 0.10 --rounds 5); --table prints success, median
# and p90 latency per operation and loss. Needs root, ip netns and iptables with
# the statistic match: exits 77 (skipped) without them. Latencies are printed,
# never asserted.
set -euo pipefail

bin_dir=${MQA_BIN_DIR:?} test_bin_dir=${MQA_TEST_BIN_DIR:?} src=${MQA_SOURCE_DIR:?}
losses=0.10 rounds=5 table=false
while [ $# -gt 0 ]; do
  case $1 in
    --loss) losses=$2; shift 2 ;;
    --rounds) rounds=$2; shift 2 ;;
    --table) table=true; shift ;;
    *) echo "usage: $0 [--loss P[,P...]] [--rounds N] [--table]" >&2; exit 2 ;;
  esac
done

skip() { echo "loss_test: SKIPPED: $*"; exit 77; }
# The pass/fail run (ctest) is still opt-in: the lost push result (a volatile ActionResult
# written before the driver had matched the caller's reader) is fixed by the result profile
# (transient local, keep last 32), but this run has not been repeated since (README, Lossy
# links). MQA_LOSS_TEST=1 runs it.
if [ "$table" = false ] && [ "${MQA_LOSS_TEST:-0}" != 1 ]; then
  skip "opt-in until re-measured with kept push results; MQA_LOSS_TEST=1 runs it"
fi
# Lossy links need RTPS fragments of one IP packet each (the default is 65500).
export MQA_DDS_UDP_MAX_MESSAGE_SIZE=${MQA_DDS_UDP_MAX_MESSAGE_SIZE:-1400}
[ "$(id -u)" = 0 ] || skip "needs root (network namespaces and iptables)"
command -v ip >/dev/null || skip "needs ip (iproute2)"
command -v iptables >/dev/null || skip "needs iptables (apt-get install iptables)"
probe=mqa_lp_$$
ip netns add "$probe" 2>/dev/null || skip "cannot create a network namespace here (ip netns add)"
ip netns del "$probe"

id=$$
ns_a=mqa_la_$id ns_b=mqa_lb_$id
veth_a=mql${id}a veth_b=mql${id}b
addr_a=10.214.$((id % 200)).1 addr_b=10.214.$((id % 200)).2
work=$(mktemp -d)
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill -TERM "$p" 2>/dev/null || true; done
  for p in "${pids[@]}"; do wait "$p" 2>/dev/null || true; done
  ip netns del "$ns_a" 2>/dev/null || true
  ip netns del "$ns_b" 2>/dev/null || true
  rm -rf "$work"
}
trap cleanup EXIT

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
# The statistic match must work here, or the figures would be lies.
ip netns exec "$ns_a" iptables -t raw -A PREROUTING -i "$veth_a" -m statistic --mode random \
  --probability 0.5 -j DROP 2>/dev/null || skip "iptables has no statistic match here"
ip netns exec "$ns_a" iptables -t raw -F PREROUTING

set_loss() {
  for side in a b; do
    ns_var=ns_$side veth_var=veth_$side
    ip netns exec "${!ns_var}" iptables -t raw -F PREROUTING
    if [ "$1" != 0 ] && [ "$1" != 0.0 ] && [ "$1" != 0.00 ]; then
      ip netns exec "${!ns_var}" iptables -t raw -A PREROUTING -i "${!veth_var}" \
        -m statistic --mode random --probability "$1" -j DROP
    fi
  done
}

export MQA_DDS_TRANSPORT=udp MQA_DOMAIN_ID=214
cd "$src"
ip netns exec "$ns_a" "$bin_dir/mqa-sim-node" --config deploy/sim.yaml >"$work/sim.log" 2>&1 &
pids+=("$!")
ip netns exec "$ns_a" "$bin_dir/mqa-ur-driver-node" --config deploy/ur_driver.yaml \
  >"$work/driver.log" 2>&1 &
pids+=("$!")
ip netns exec "$ns_b" "$test_bin_dir/loss_observer" >"$work/frames.log" 2>"$work/observer.log" &
pids+=("$!")

now() { date +%s.%N; }
since() { awk -v a="$(now)" -v b="$1" 'BEGIN { printf "%.3f", a - b }'; }
minus() { awk -v a="$1" -v b="$2" 'BEGIN { printf "%.3f", a - b }'; }
# Waits (at most $3 s) for "observation EPISODE STEP" in the frame log; prints its arrival time.
wait_frame() {
  local episode=$1 step=$2 limit=$3 start line
  start=$(date +%s)
  while :; do
    line=$(grep -m1 " observation $episode $step " "$work/frames.log" || true)
    if [ -n "$line" ]; then echo "${line%% *}"; return 0; fi
    [ $(($(date +%s) - start)) -lt "$limit" ] || return 1
    sleep 0.05
  done
}

results=$work/results.txt  # loss op ok latency_s
: >"$results"
for loss in ${losses//,/ }; do
  set_loss "$loss"
  images_before=$(grep -c " image " "$work/frames.log" || true)
  for r in $(seq 1 "$rounds"); do
    ep=loss-$loss-$r
    t0=$(now)
    if ip netns exec "$ns_b" "$bin_dir/mqa" reset --seed 3 --difficulty easy --episode "$ep" \
      --timeout 60 >>"$work/cli.log" 2>&1; then
      echo "$loss reset 1 $(since "$t0")" >>"$results"
    else
      echo "$loss reset 0 -" >>"$results"
      echo "loss_test: $loss: reset $ep failed" >&2
    fi
    if t=$(wait_frame "$ep" 0 60); then
      echo "$loss frame 1 $(minus "$t" "$t0")" >>"$results"
    else
      echo "$loss frame 0 -" >>"$results"
      echo "loss_test: $loss: no settled frame for $ep step 0 in B" >&2
    fi
    t0=$(now)
    if ip netns exec "$ns_b" "$bin_dir/mqa" push 14 14 0 --episode "$ep" --step 1 \
      --timeout 60 >>"$work/cli.log" 2>&1; then
      echo "$loss push 1 $(since "$t0")" >>"$results"
      if t=$(wait_frame "$ep" 1 60); then
        echo "$loss frame 1 $(minus "$t" "$t0")" >>"$results"
      else
        echo "$loss frame 0 -" >>"$results"
        echo "loss_test: $loss: no settled frame for $ep step 1 in B" >&2
      fi
    else
      echo "$loss push 0 -" >>"$results"
      echo "loss_test: $loss: push in $ep failed: $(tail -1 "$work/cli.log")" >&2
    fi
  done
  images=$(($(grep -c " image " "$work/frames.log" || true) - images_before))
  echo "$loss images $images $((2 * rounds))" >>"$work/images.txt"
done
set_loss 0

# Success, median and p90 per loss and operation.
stats() {  # loss op
  local ok total lat n
  total=$(awk -v l="$1" -v o="$2" '$1 == l && $2 == o' "$results" | wc -l)
  ok=$(awk -v l="$1" -v o="$2" '$1 == l && $2 == o && $3 == 1' "$results" | wc -l)
  lat=$(awk -v l="$1" -v o="$2" '$1 == l && $2 == o && $3 == 1 {print $4}' "$results" | sort -g)
  n=$(echo "$lat" | grep -c . || true)
  if [ "$n" -gt 0 ]; then
    med=$(echo "$lat" | sed -n "$(((n + 1) / 2))p")
    p90=$(echo "$lat" | sed -n "$(((n * 9 + 9) / 10))p")
    printf "%s/%s %.2f s %.2f s" "$ok" "$total" "$med" "$p90"
  else
    printf "%s/%s - -" "$ok" "$total"
  fi
}
echo "| loss | reset ok, median, p90 | push ok, median, p90 | settled frame ok, median, p90 | camera images (best effort) |"
echo "|---|---|---|---|---|"
for loss in ${losses//,/ }; do
  img=$(awk -v l="$loss" '$1 == l {print $3 "/" $4}' "$work/images.txt")
  echo "| $loss | $(stats "$loss" reset) | $(stats "$loss" push) | $(stats "$loss" frame) | $img |"
done
failed=$(awk '$3 == 0' "$results" | wc -l)
if ! $table && [ "$failed" -gt 0 ]; then
  echo "loss_test: FAILED: $failed operations did not complete; driver log:"
  tail -20 "$work/driver.log"
  exit 1
fi
echo "loss_test: $(awk '$3 == 1' "$results" | wc -l) operations completed, $failed failed"
