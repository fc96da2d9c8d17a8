#include "components/cli/bench_dds_command.h"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <thread>
#include <vector>

#include "components/cli/cli11_parse.h"
#include "components/common/dds/publisher.h"
#include "components/common/dds/subscriber.h"
#include "components/common/stats/percentile.h"
#include "mqa/msg/BenchSamplePubSubTypes.h"

extern char** environ;

namespace mqa::cli {

namespace {

constexpr std::string_view kBenchTopic = "rt/mqa/bench";
constexpr uint64_t kEndMarker = ~uint64_t{0};
// 224x224 rgb8 + 224x224 32FC1.
constexpr size_t kRgbdBytes = 224 * 224 * 3 + 224 * 224 * 4;

int64_t RealtimeNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

struct Scenario {
  std::string name;
  size_t bytes;
  double rate_hz;                           // 0: flat out
  std::optional<dds::Transport> transport;  // empty: MQA_DDS_TRANSPORT, else shm+udp
  dds::QosProfile profile = dds::QosProfile::kSensorData;
};

struct Result {
  Scenario scenario;
  size_t sent = 0;
  size_t received = 0;
  double p50_us = 0, p90_us = 0, p99_us = 0;
};

dds::ParticipantOptions BenchParticipant(const std::string& name, const Scenario& s, int domain) {
  dds::ParticipantOptions o;
  o.name = name;
  o.transport = s.transport;
  o.domain_id = domain;
  return o;
}

// What a receiver saw: one-way latencies (us) and, from the end marker, how
// many samples the sender wrote (0 when no end marker arrived).
struct Received {
  std::vector<double> latencies_us;
  uint64_t sent_by_peer = 0;
};

// Receives until the end marker or `timeout_s`. The end marker carries the
// sender's count in send_ns.
Received Receive(const Scenario& s, int domain, double timeout_s) {
  Received r;
  r.latencies_us.reserve(100000);
  std::mutex m;
  bool done = false;
  dds::Participant participant(BenchParticipant("bench-rx", s, domain));
  dds::Subscriber<mqa::msg::BenchSamplePubSubType> sub(
      participant, kBenchTopic, s.profile,
      [&](const mqa::msg::BenchSample& sample, const dds::ReceiveInfo&) {
        const int64_t now = RealtimeNs();
        std::lock_guard<std::mutex> lock(m);
        if (sample.seq() == kEndMarker) {
          done = true;
          r.sent_by_peer = static_cast<uint64_t>(sample.send_ns());
        } else if (!done) {
          r.latencies_us.push_back(static_cast<double>(now - sample.send_ns()) / 1000.0);
        }
      });
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  for (;;) {
    {
      std::lock_guard<std::mutex> lock(m);
      if (done) break;
    }
    if (std::chrono::steady_clock::now() > deadline) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  std::lock_guard<std::mutex> lock(m);
  return r;
}

// Sends `samples` samples of `s` once a reader matched (within wait_s); returns
// how many were written, or -1 when no reader matched.
int64_t Send(const Scenario& s, size_t samples, int domain, double wait_s) {
  dds::Participant participant(BenchParticipant("bench-tx", s, domain));
  dds::Publisher<mqa::msg::BenchSamplePubSubType> pub(participant, kBenchTopic, s.profile);
  if (!pub.WaitForSubscribers(1, wait_s)) return -1;
  // Give the reader's side of discovery a moment to complete too.
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  int64_t sent = 0;
  mqa::msg::BenchSample sample;
  sample.payload().assign(s.bytes, 0x5a);
  const auto period = s.rate_hz > 0 ? std::chrono::duration<double>(1.0 / s.rate_hz)
                                    : std::chrono::duration<double>(0);
  auto next = std::chrono::steady_clock::now();
  for (size_t i = 0; i < samples; ++i) {
    if (s.rate_hz > 0) {
      std::this_thread::sleep_until(next);
      next += std::chrono::duration_cast<std::chrono::steady_clock::duration>(period);
    }
    sample.seq(i);
    sample.send_ns(RealtimeNs());
    if (pub.Publish(sample)) ++sent;
  }
  // Let the last samples land (reliable: until acknowledged), then tell the
  // receiver to stop; the marker carries the count.
  if (s.profile != dds::QosProfile::kSensorData) {
    pub.writer().wait_for_acknowledgments(eprosima::fastrtps::Duration_t(30.0));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  mqa::msg::BenchSample end;
  end.seq(kEndMarker);
  end.send_ns(sent);
  for (int i = 0; i < 20; ++i) {
    pub.Publish(end);
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  if (s.profile != dds::QosProfile::kSensorData) {
    pub.writer().wait_for_acknowledgments(eprosima::fastrtps::Duration_t(10.0));
  }
  return sent;
}

// The receiving process of the in-process benchmark: writes the count and
// latencies (us) to `fd`.
[[noreturn]] void RunReceiver(const Scenario& s, int domain, int fd, double timeout_s) {
  const Received r = Receive(s, domain, timeout_s);
  const uint64_t n = r.latencies_us.size();
  (void)!write(fd, &n, sizeof(n));
  (void)!write(fd, r.latencies_us.data(), n * sizeof(double));
  close(fd);
  _exit(0);
}

bool ReadAll(int fd, void* data, size_t size) {
  auto* p = static_cast<char*>(data);
  while (size > 0) {
    const ssize_t r = read(fd, p, size);
    if (r <= 0) return false;
    p += r;
    size -= static_cast<size_t>(r);
  }
  return true;
}

Result RunScenario(const Scenario& s, size_t samples, int domain) {
  Result result{s};
  const double send_time_s = s.rate_hz > 0 ? samples / s.rate_hz : 5.0;
  int fds[2];
  if (pipe(fds) != 0) throw std::runtime_error("pipe failed");
  // The receiver is a fresh process (this binary again): a forked copy of a
  // process that already ran DDS inherits its threads' state and cannot work.
  const std::string timeout = std::to_string(send_time_s + 20.0);
  const std::string domain_text = std::to_string(domain);
  const char* transport = s.transport == dds::Transport::kShm ? "shm" : "udp";
  std::vector<const char*> argv = {
      "mqa",     "bench",        "dds",           "--rx",        "--rx-transport",
      transport, "--rx-timeout", timeout.c_str(), "--domain-id", domain_text.c_str(),
      nullptr};
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, fds[1], STDOUT_FILENO);
  posix_spawn_file_actions_addclose(&actions, fds[0]);
  pid_t child = -1;
  const int rc = posix_spawn(&child, "/proc/self/exe", &actions, nullptr,
                             const_cast<char* const*>(argv.data()), environ);
  posix_spawn_file_actions_destroy(&actions);
  close(fds[1]);
  if (rc != 0) {
    close(fds[0]);
    throw std::runtime_error("cannot start the receiver process");
  }
  const int64_t sent = Send(s, samples, domain, 15.0);
  if (sent < 0) {
    std::fprintf(stderr, "bench dds: %s: receiver did not match\n", s.name.c_str());
  } else {
    result.sent = static_cast<size_t>(sent);
  }
  uint64_t n = 0;
  std::vector<double> lat;
  if (ReadAll(fds[0], &n, sizeof(n))) {
    lat.resize(n);
    if (!ReadAll(fds[0], lat.data(), n * sizeof(double))) lat.clear();
  }
  close(fds[0]);
  waitpid(child, nullptr, 0);
  result.received = lat.size();
  result.p50_us = stats::Percentile(lat, 0.50);
  result.p90_us = stats::Percentile(lat, 0.90);
  result.p99_us = stats::Percentile(lat, 0.99);
  return result;
}

// Median time to memcpy `bytes` between two warm buffers (us).
double MemcpyMedianUs(size_t bytes) {
  std::vector<uint8_t> a(bytes, 1), b(bytes, 2);
  std::vector<double> t;
  for (int i = 0; i < 301; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    std::memcpy(b.data(), a.data(), bytes);
    const auto t1 = std::chrono::steady_clock::now();
    a[i % bytes] = b[(i * 7) % bytes];  // keep the copy observable
    t.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
  }
  return stats::Percentile(t, 0.5);
}

// One half of a two-host benchmark (--tx-only on one host, --rx-only on the
// other, same --domain-id, --size, --profile and --profiles). One-way latency
// across hosts is only as good as the hosts' clock agreement (it uses the
// realtime clock); network namespaces on one host share it.
// The command line of mqa bench dds (defaults as shown).
struct BenchDdsArgs {
  int domain = 90;
  size_t samples = 0;  // 0: the default of the mode
  std::string rx_transport = "shm", profiles, profile = "sensor_data", size = "rgbd", transport;
  double rx_timeout_s = 30.0, rate_hz = 30.0, wait_s = 60.0, timeout_s = 120.0;
  bool quick = false, json = false, rx = false, tx_only = false, rx_only = false;
};

int RunHalf(const BenchDdsArgs& args, int domain) {
  Scenario s;
  const std::string& size = args.size;
  if (size == "rgbd") {
    s.bytes = kRgbdBytes;
  } else if (size == "16B") {
    s.bytes = 16;
  } else {
    size_t used = 0;
    long long bytes = 0;
    try {
      bytes = std::stoll(size, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != size.size() || bytes < 1 || bytes > (64 << 20)) {
      std::fprintf(stderr, "mqa bench dds: --size: expected 16B, rgbd or 1..%d bytes, got '%s'\n",
                   64 << 20, size.c_str());
      return 2;
    }
    s.bytes = static_cast<size_t>(bytes);
  }
  s.rate_hz = args.rate_hz;
  s.profile = dds::ParseProfile(args.profile);
  if (!args.transport.empty()) s.transport = dds::ParseTransport(args.transport);
  s.name = size + "/" + std::string(dds::ProfileName(s.profile));
  const size_t samples = args.samples > 0 ? args.samples : 100;
  if (args.tx_only) {
    const double wait_s = args.wait_s;
    const int64_t sent = Send(s, samples, domain, wait_s);
    if (sent < 0) {
      std::fprintf(stderr, "bench dds --tx-only: no reader matched within %.1f s\n", wait_s);
      return 1;
    }
    if (args.json) {
      std::printf("{\"scenario\": \"%s\", \"sent\": %lld}\n", s.name.c_str(),
                  static_cast<long long>(sent));
    } else {
      std::printf("%s: sent %lld\n", s.name.c_str(), static_cast<long long>(sent));
    }
    return 0;
  }
  const Received r = Receive(s, domain, args.timeout_s);
  const double delivered =
      r.sent_by_peer > 0 ? static_cast<double>(r.latencies_us.size()) / r.sent_by_peer : 0.0;
  if (args.json) {
    nlohmann::ordered_json j;
    j["scenario"] = s.name;
    j["bytes"] = s.bytes;
    j["sent"] = r.sent_by_peer;
    j["received"] = r.latencies_us.size();
    j["delivered"] = delivered;
    j["end_marker"] = r.sent_by_peer > 0;
    j["p50_us"] = stats::Percentile(r.latencies_us, 0.50);
    j["p90_us"] = stats::Percentile(r.latencies_us, 0.90);
    j["p99_us"] = stats::Percentile(r.latencies_us, 0.99);
    std::printf("%s\n", j.dump(2).c_str());
  } else {
    std::printf("%s: received %zu of %llu%s (%.1f %%), p50 %.1f us, p90 %.1f us, p99 %.1f us\n",
                s.name.c_str(), r.latencies_us.size(),
                static_cast<unsigned long long>(r.sent_by_peer),
                r.sent_by_peer > 0 ? "" : " (no end marker: count unknown)", 100.0 * delivered,
                stats::Percentile(r.latencies_us, 0.50), stats::Percentile(r.latencies_us, 0.90),
                stats::Percentile(r.latencies_us, 0.99));
  }
  return r.latencies_us.empty() ? 1 : 0;
}

}  // namespace

int RunBenchDdsCommand(const std::vector<std::string>& raw) {
  CLI::App app{"mqa bench dds: one-way DDS latency and delivery (two processes, or two hosts)",
               "mqa bench dds"};
  BenchDdsArgs args;
  app.add_flag("--quick", args.quick, "fewer samples (60 per scenario)");
  app.add_flag("--json", args.json, "print the figures as JSON");
  app.add_option("--samples", args.samples, "samples per scenario (default 300, --quick 60)")
      ->check(CLI::Range(1, 1000000));
  app.add_option("--domain-id", args.domain, "DDS domain of the run")->check(CLI::Range(0, 232));
  app.add_option("--profiles", args.profiles, "QoS XML for every participant (MQA_DDS_PROFILES)");
  // One half of a two-host run.
  app.add_flag("--tx-only", args.tx_only, "two hosts: the sending half");
  app.add_flag("--rx-only", args.rx_only, "two hosts: the receiving half")->excludes("--tx-only");
  app.add_option("--size", args.size, "two hosts: 16B | rgbd | BYTES");
  app.add_option("--profile", args.profile, "two hosts: QoS profile")
      ->check(CLI::IsMember({"sensor_data", "command", "latest_state"}));
  app.add_option("--transport", args.transport, "two hosts: transport")
      ->check(CLI::IsMember({"udp", "shm", "shm+udp"}));
  app.add_option("--rate", args.rate_hz, "two hosts: send rate (0: flat out)")
      ->check(CLI::Range(0.0, 1e6));
  app.add_option("--wait", args.wait_s, "two hosts: seconds the sender waits for a reader")
      ->check(CLI::Range(0.1, 1e6));
  app.add_option("--timeout", args.timeout_s, "two hosts: seconds the receiver waits")
      ->check(CLI::Range(0.1, 1e6));
  // The receiver process this command starts for each scenario (internal).
  app.add_flag("--rx", args.rx)->group("");  // group "": not in --help
  app.add_option("--rx-transport", args.rx_transport)
      ->check(CLI::IsMember({"udp", "shm", "shm+udp"}))
      ->group("");
  app.add_option("--rx-timeout", args.rx_timeout_s)->check(CLI::Range(1.0, 1e6))->group("");
  if (const auto rc = ParseCommandLine(app, raw)) return *rc;
  const int domain = args.domain;
  // --profiles FILE: every participant of the run (and the receiver process)
  // loads it, as with MQA_DDS_PROFILES.
  if (!args.profiles.empty()) setenv("MQA_DDS_PROFILES", args.profiles.c_str(), 1);
  if (args.rx) {
    // Receiver half (started by the sender half below); results go to stdout.
    Scenario s{"rx", 0, 0, dds::ParseTransport(args.rx_transport), dds::QosProfile::kSensorData};
    RunReceiver(s, domain, STDOUT_FILENO, args.rx_timeout_s);
  }
  if (args.tx_only || args.rx_only) return RunHalf(args, domain);
  const bool quick = args.quick;
  const size_t samples = args.samples > 0 ? args.samples : (quick ? 60 : 300);
  if (samples < 10) {
    std::fprintf(stderr, "mqa bench dds: --samples: at least 10 per scenario, got %zu\n", samples);
    return 2;
  }

  std::vector<Scenario> scenarios;
  for (auto [tname, transport] :
       {std::pair{"shm", dds::Transport::kShm}, std::pair{"udp", dds::Transport::kUdp}}) {
    for (auto [sname, bytes] : {std::pair{"16B", size_t{16}}, std::pair{"rgbd", kRgbdBytes}}) {
      for (double rate : {30.0, 0.0}) {
        scenarios.push_back({std::string(sname) + "/" + (rate > 0 ? "30Hz" : "flat") + "/" + tname,
                             bytes, rate, transport, dds::QosProfile::kSensorData});
      }
    }
  }

  const double memcpy_16_us = MemcpyMedianUs(16);
  const double memcpy_rgbd_us = MemcpyMedianUs(kRgbdBytes);
  std::vector<Result> results;
  for (const Scenario& s : scenarios) {
    std::fprintf(stderr, "bench dds: %-18s ...\r", s.name.c_str());
    results.push_back(RunScenario(s, s.rate_hz > 0 ? samples : samples * 5, domain));
  }
  std::fprintf(stderr, "%40s\r", "");

  if (args.json) {
    nlohmann::ordered_json j;
    j["memcpy_us"] = {{"16B", memcpy_16_us}, {"rgbd", memcpy_rgbd_us}};
    j["rgbd_bytes"] = kRgbdBytes;
    for (const Result& r : results) {
      j["scenarios"][r.scenario.name] = {
          {"sent", r.sent},
          {"received", r.received},
          {"delivered", r.sent ? static_cast<double>(r.received) / r.sent : 0.0},
          {"p50_us", r.p50_us},
          {"p90_us", r.p90_us},
          {"p99_us", r.p99_us}};
    }
    std::printf("%s\n", j.dump(2).c_str());
  } else {
    std::printf("memcpy median: 16 B %.3f us, RGB-D %zu B %.1f us\n", memcpy_16_us, kRgbdBytes,
                memcpy_rgbd_us);
    std::printf("%-18s %7s %9s %9s %9s %9s %10s\n", "scenario", "sent", "delivered", "p50_us",
                "p90_us", "p99_us", "p50/memcpy");
    for (const Result& r : results) {
      const double ref = r.scenario.bytes > 16 ? memcpy_rgbd_us : memcpy_16_us;
      std::printf("%-18s %7zu %8.1f%% %9.1f %9.1f %9.1f %9.1fx\n", r.scenario.name.c_str(), r.sent,
                  r.sent ? 100.0 * r.received / r.sent : 0.0, r.p50_us, r.p90_us, r.p99_us,
                  ref > 0 ? r.p50_us / ref : 0.0);
    }
    std::printf(
        "target: rgbd/30Hz p50 <= 2 x memcpy + 50 us = %.1f us, p99 <= 1000 us, 100%% "
        "delivered\n",
        2 * memcpy_rgbd_us + 50.0);
  }
  return 0;
}

}  // namespace mqa::cli
