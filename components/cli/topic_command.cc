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

#include "components/cli/cli11_parse.h"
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

int List(double wait_s) {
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

// nullptr (the known topics printed) for a topic mqa does not know.
const dds::TopicInfo* ResolveTopic(const std::string& name) {
  const dds::TopicInfo* topic = dds::FindTopic(name);
  if (topic == nullptr) {
    std::string known;
    for (const auto& t : dds::kTopics) known += "\n  " + std::string(t.name);
    std::fprintf(stderr, "mqa topic: unknown topic '%s'; mqa topics are:%s\n", name.c_str(),
                 known.c_str());
  }
  return topic;
}

int Echo(const dds::TopicInfo& topic, int64_t max_count, double timeout_s) {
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

int Hz(const dds::TopicInfo& topic, double duration_s) {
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
  CLI::App app{"mqa topic: inspect the DDS topics", "mqa topic"};
  app.require_subcommand(1);
  double wait_s = 1.5, timeout_s = -1.0, duration_s = -1.0;
  int64_t count = 0;
  std::string echo_topic, hz_topic;
  CLI::App* list = app.add_subcommand("list", "every topic seen on the domain, with its type");
  list->add_option("--wait", wait_s, "seconds of discovery")->check(CLI::Range(0.0, 600.0));
  CLI::App* echo = app.add_subcommand("echo", "print the messages of a topic");
  echo->add_option("TOPIC", echo_topic, "e.g. rt/mqa/scene_graph or /mqa/scene_graph")->required();
  echo->add_option("--count", count, "stop after N messages (0: never)")
      ->check(CLI::Range(int64_t{0}, int64_t{INT64_MAX}));
  echo->add_option("--timeout", timeout_s, "give up after S seconds (-1: never)")
      ->check(CLI::Range(-1.0, 1e9));
  CLI::App* hz = app.add_subcommand("hz", "the rate of a topic, once a second");
  hz->add_option("TOPIC", hz_topic, "e.g. rt/mqa/health")->required();
  hz->add_option("--duration", duration_s, "stop after S seconds (-1: never)")
      ->check(CLI::Range(-1.0, 1e9));
  if (const auto rc = ParseCommandLine(app, args)) return *rc;
  const dds::TopicInfo* topic = nullptr;
  if (echo->parsed() || hz->parsed()) {
    topic = ResolveTopic(echo->parsed() ? echo_topic : hz_topic);
    if (topic == nullptr) return 2;
  }
  // Ctrl-C ends list/echo/hz through sigwait; block it before DDS threads start.
  BlockTerminationSignals();
  if (list->parsed()) return List(wait_s);
  if (echo->parsed()) return Echo(*topic, count, timeout_s);
  return Hz(*topic, duration_s);
}

}  // namespace mqa::cli
