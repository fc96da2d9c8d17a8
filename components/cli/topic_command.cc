#include "components/cli/topic_command.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "components/cli/cli_args.h"
#include "components/cli/typed_echo.h"
#include "components/common/node/signals.h"

namespace mqa::cli {

namespace fdds = eprosima::fastdds::dds;

namespace {

// Collects every topic that a writer or reader of the domain announces.
class DiscoveryListener : public fdds::DomainParticipantListener {
 public:
  struct Entry {
    std::string type;
    std::set<std::string> writers, readers;  // GUIDs, so re-announcements count once
  };

  void on_publisher_discovery(fdds::DomainParticipant*,
                              eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) override {
    Add(info.info.topicName().to_string(), info.info.typeName().to_string(),
        ToString(info.info.guid()), true, info.status);
  }
  void on_subscriber_discovery(fdds::DomainParticipant*,
                               eprosima::fastrtps::rtps::ReaderDiscoveryInfo&& info) override {
    Add(info.info.topicName().to_string(), info.info.typeName().to_string(),
        ToString(info.info.guid()), false, info.status);
  }

  std::map<std::string, Entry> Snapshot() {
    std::lock_guard<std::mutex> lock(mutex_);
    return topics_;
  }

 private:
  static std::string ToString(const eprosima::fastrtps::rtps::GUID_t& guid) {
    std::ostringstream s;
    s << guid;
    return s.str();
  }
  template <class Status>
  void Add(const std::string& topic, const std::string& type, const std::string& guid, bool writer,
           Status) {
    std::lock_guard<std::mutex> lock(mutex_);
    Entry& e = topics_[topic];
    e.type = type;
    (writer ? e.writers : e.readers).insert(guid);
  }
  std::mutex mutex_;
  std::map<std::string, Entry> topics_;
};

int List(const CliArgs& args) {
  const double wait_s = args.GetDouble("--wait", 1.5, 0.0, 600.0);
  DiscoveryListener listener;
  dds::ParticipantOptions o;
  o.name = "mqa-topic-list";
  o.listener = &listener;
  int count = 0;
  {
    dds::Participant participant(o);
    WaitForTerminationSignal(wait_s);
    const auto topics = listener.Snapshot();
    std::printf("%-36s %-40s %4s %4s  %s\n", "TOPIC", "TYPE", "PUB", "SUB", "QOS");
    for (const auto& [name, e] : topics) {
      const dds::TopicInfo* known = dds::FindTopic(name);
      std::printf("%-36s %-40s %4zu %4zu  %s\n", name.c_str(), e.type.c_str(), e.writers.size(),
                  e.readers.size(),
                  known ? std::string(dds::ProfileName(known->qos)).c_str() : "(not mqa)");
      ++count;
    }
  }
  if (count == 0) {
    std::fprintf(stderr,
                 "mqa topic list: no topics seen on domain %s within %.1f s (is anything "
                 "running? same MQA_DOMAIN_ID?)\n",
                 std::getenv("MQA_DOMAIN_ID") ? std::getenv("MQA_DOMAIN_ID") : "0", wait_s);
  }
  return 0;
}

const dds::TopicInfo& ResolveTopic(const CliArgs& args, const char* verb) {
  if (args.positional().empty()) {
    throw std::invalid_argument(std::string("mqa topic ") + verb + ": missing TOPIC");
  }
  const dds::TopicInfo* topic = dds::FindTopic(args.positional()[0]);
  if (topic == nullptr) {
    std::string known;
    for (const auto& t : dds::kTopics) known += "\n  " + std::string(t.name);
    throw std::invalid_argument("unknown topic '" + args.positional()[0] +
                                "'; mqa topics are:" + known);
  }
  return *topic;
}

int Echo(const CliArgs& args) {
  const dds::TopicInfo& topic = ResolveTopic(args, "echo");
  const int64_t max_count = args.GetInt("--count", 0, 0, INT64_MAX);
  const double timeout_s = args.GetDouble("--timeout", -1.0, -1.0, 1e9);
  std::atomic<int64_t> seen{0};
  std::mutex out;
  dds::ParticipantOptions o;
  o.name = "mqa-topic-echo";
  dds::Participant participant(o);
  auto sub = SubscribeFormatted(participant, topic, [&](const std::string& text, int64_t) {
    std::lock_guard<std::mutex> lock(out);
    if (max_count > 0 && seen.load() >= max_count) return;
    std::printf("%s\n---\n", text.c_str());
    std::fflush(stdout);
    seen.fetch_add(1);
  });
  // Wait for a signal, the count, or the timeout.
  const auto start = std::chrono::steady_clock::now();
  for (;;) {
    if (WaitForTerminationSignal(0.05) != 0) break;
    if (max_count > 0 && seen.load() >= max_count) break;
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (timeout_s >= 0 && elapsed > timeout_s) {
      if (seen.load() == 0) {
        std::fprintf(stderr, "mqa topic echo: no message on %s within %.1f s (%d publishers)\n",
                     std::string(topic.name).c_str(), timeout_s, sub->matched_publishers());
        return 3;
      }
      break;
    }
  }
  return 0;
}

int Hz(const CliArgs& args) {
  const dds::TopicInfo& topic = ResolveTopic(args, "hz");
  const double duration_s = args.GetDouble("--duration", -1.0, -1.0, 1e9);
  std::mutex m;
  std::vector<double> arrivals_s;
  const auto start = std::chrono::steady_clock::now();
  auto now_s = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  dds::ParticipantOptions o;
  o.name = "mqa-topic-hz";
  dds::Participant participant(o);
  auto sub = SubscribeFormatted(participant, topic, [&](const std::string&, int64_t) {
    std::lock_guard<std::mutex> lock(m);
    arrivals_s.push_back(now_s());
  });
  size_t reported = 0;
  // Report once a second: rate over the arrivals in the last window.
  for (;;) {
    if (WaitForTerminationSignal(1.0) != 0) break;
    std::lock_guard<std::mutex> lock(m);
    if (arrivals_s.size() >= 2 && arrivals_s.size() != reported) {
      reported = arrivals_s.size();
      const size_t n = std::min<size_t>(arrivals_s.size(), 1000);
      const double* first = &arrivals_s[arrivals_s.size() - n];
      std::vector<double> gaps;
      for (size_t i = 1; i < n; ++i) gaps.push_back(first[i] - first[i - 1]);
      std::sort(gaps.begin(), gaps.end());
      const double span = first[n - 1] - first[0];
      std::printf("average rate: %.3f Hz  min: %.4fs max: %.4fs median: %.4fs window: %zu\n",
                  (n - 1) / span, gaps.front(), gaps.back(), gaps[gaps.size() / 2], n);
      std::fflush(stdout);
    } else if (arrivals_s.size() < 2) {
      std::printf("no new messages (%zu received, %d publishers)\n", arrivals_s.size(),
                  sub->matched_publishers());
      std::fflush(stdout);
    }
    if (duration_s >= 0 && now_s() > duration_s) break;
  }
  return 0;
}

}  // namespace

int RunTopicCommand(const std::vector<std::string>& args) {
  if (args.empty() || args[0] == "--help") {
    std::printf(
        "usage: mqa topic list [--wait S]\n"
        "       mqa topic echo TOPIC [--count N] [--timeout S]\n"
        "       mqa topic hz TOPIC [--duration S]\n");
    return args.empty() ? 2 : 0;
  }
  // Ctrl-C ends list/echo/hz through sigwait; block it before DDS threads start.
  BlockTerminationSignals();
  const std::string verb = args[0];
  const std::vector<std::string> rest(args.begin() + 1, args.end());
  if (verb == "list") return List(CliArgs(rest, {"--wait"}, {}));
  if (verb == "echo") return Echo(CliArgs(rest, {"--count", "--timeout"}, {}));
  if (verb == "hz") return Hz(CliArgs(rest, {"--duration"}, {}));
  throw std::invalid_argument("mqa topic: unknown verb '" + verb + "' (list, echo, hz)");
}

}  // namespace mqa::cli
