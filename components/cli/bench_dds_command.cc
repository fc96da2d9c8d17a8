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
#include <stdexcept>
#include <thread>
#include <vector>

#include "components/cli/cli_args.h"
#include "components/common/dds/publisher.h"
#include "components/common/dds/subscriber.h"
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
  double rate_hz;  // 0: flat out
  dds::Transport transport;
};

struct Result {
  Scenario scenario;
  size_t sent = 0;
  size_t received = 0;
  double p50_us = 0, p90_us = 0, p99_us = 0;
};

double Percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const size_t i = std::min(v.size() - 1, static_cast<size_t>(q * (v.size() - 1) + 0.5));
  return v[i];
}

dds::ParticipantOptions BenchParticipant(const std::string& name, dds::Transport transport,
                                         int domain) {
  dds::ParticipantOptions o;
  o.name = name;
  o.transport = transport;
  o.domain_id = domain;
  return o;
}

// The receiving process: records one-way latency of every sample until the end
// marker or a timeout, then writes the count and latencies (us) to `fd`.
[[noreturn]] void RunReceiver(const Scenario& s, int domain, int fd, double timeout_s) {
  std::vector<double> latencies_us;
  latencies_us.reserve(100000);
  std::mutex m;
  bool done = false;
  {
    dds::Participant participant(BenchParticipant("bench-rx", s.transport, domain));
    dds::Subscriber<mqa::msg::BenchSamplePubSubType> sub(
        participant, kBenchTopic, dds::QosProfile::kSensorData,
        [&](const mqa::msg::BenchSample& sample, const dds::ReceiveInfo&) {
          const int64_t now = RealtimeNs();
          std::lock_guard<std::mutex> lock(m);
          if (sample.seq() == kEndMarker) {
            done = true;
          } else if (!done) {
            latencies_us.push_back(static_cast<double>(now - sample.send_ns()) / 1000.0);
          }
        });
    const auto deadline =
        std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    for (;;) {
      {
        std::lock_guard<std::mutex> lock(m);
        if (done) break;
      }
      if (std::chrono::steady_clock::now() > deadline) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  }
  const uint64_t n = latencies_us.size();
  (void)!write(fd, &n, sizeof(n));
  (void)!write(fd, latencies_us.data(), n * sizeof(double));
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
  {
    dds::Participant participant(BenchParticipant("bench-tx", s.transport, domain));
    dds::Publisher<mqa::msg::BenchSamplePubSubType> pub(participant, kBenchTopic,
                                                        dds::QosProfile::kSensorData);
    if (pub.WaitForSubscribers(1, 15.0)) {
      // Give the reader's side of discovery a moment to complete too.
      std::this_thread::sleep_for(std::chrono::milliseconds(300));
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
        if (pub.Publish(sample)) ++result.sent;
      }
      // Let the last samples land, then tell the receiver to stop.
      std::this_thread::sleep_for(std::chrono::milliseconds(500));
      mqa::msg::BenchSample end;
      end.seq(kEndMarker);
      for (int i = 0; i < 20; ++i) {
        pub.Publish(end);
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
      }
    } else {
      std::fprintf(stderr, "bench dds: %s: receiver did not match\n", s.name.c_str());
    }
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
  result.p50_us = Percentile(lat, 0.50);
  result.p90_us = Percentile(lat, 0.90);
  result.p99_us = Percentile(lat, 0.99);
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
  return Percentile(t, 0.5);
}

}  // namespace

int RunBenchDdsCommand(const std::vector<std::string>& raw) {
  const CliArgs args(raw, {"--samples", "--domain-id", "--rx-transport", "--rx-timeout"},
                     {"--quick", "--json", "--rx"});
  const int domain = static_cast<int>(args.GetInt("--domain-id", 90, 0, 232));
  if (args.Has("--rx")) {
    // Receiver half (started by the sender half below); results go to stdout.
    Scenario s{"rx", 0, 0, dds::ParseTransport(args.Get("--rx-transport", "shm"))};
    RunReceiver(s, domain, STDOUT_FILENO, args.GetDouble("--rx-timeout", 30.0, 1.0, 1e6));
  }
  const bool quick = args.Has("--quick");
  const size_t samples =
      static_cast<size_t>(args.GetInt("--samples", quick ? 60 : 300, 10, 1000000));

  std::vector<Scenario> scenarios;
  for (auto [tname, transport] :
       {std::pair{"shm", dds::Transport::kShm}, std::pair{"udp", dds::Transport::kUdp}}) {
    for (auto [sname, bytes] : {std::pair{"16B", size_t{16}}, std::pair{"rgbd", kRgbdBytes}}) {
      for (double rate : {30.0, 0.0}) {
        scenarios.push_back({std::string(sname) + "/" + (rate > 0 ? "30Hz" : "flat") + "/" + tname,
                             bytes, rate, transport});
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

  if (args.Has("--json")) {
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
