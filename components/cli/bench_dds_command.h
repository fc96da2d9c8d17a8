#pragma once
#include <string>
#include <vector>

namespace mqa::cli {
// mqa bench dds [--quick] [--json] [--samples N]
// One-way latency p50/p90/p99 and delivered fraction for a 16-byte message and a
// 351 KB RGB-D sample (224x224 rgb8 + 32FC1), at 30 Hz and flat out, over shared
// memory and UDP (loopback), between two processes; a same-size memcpy measured
// in the same run is the reference.
//
// The two halves on different hosts (or network namespaces), same --domain-id:
//   mqa bench dds --rx-only [--size 16B|rgbd|BYTES] [--profile sensor_data|command|latest_state]
//                 [--profiles FILE] [--transport udp|shm|shm+udp] [--timeout S] [--json]
//   mqa bench dds --tx-only [--size ...] [--profile ...] [--profiles FILE] [--samples N]
//                 [--rate HZ (0: flat out)] [--wait S] [--json]
// The receiver prints received/sent (the sender's count comes in its end marker),
// the delivered fraction and one-way latency percentiles (realtime clock: across
// hosts only as good as their clock agreement). --profiles FILE loads an XML QoS
// file (as MQA_DDS_PROFILES) for every participant of the run.
int RunBenchDdsCommand(const std::vector<std::string>& args);
}  // namespace mqa::cli
