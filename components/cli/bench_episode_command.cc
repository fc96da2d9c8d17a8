#include "components/cli/bench_episode_command.h"

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>

#include "components/cli/bench_timeline.h"
#include "components/cli/cli11_parse.h"
#include "components/cli/episode_replies.h"
#include "components/cli/launched_system.h"
#include "components/cli/wall_clock.h"
#include "components/common/dds/publisher.h"
#include "components/common/dds/subscriber.h"
#include "components/common/stats/percentile.h"
#include "mqa/msg/ActionResultPubSubTypes.h"
#include "mqa/msg/AnswerPubSubTypes.h"
#include "mqa/msg/DetectionsPubSubTypes.h"
#include "mqa/msg/EpisodeControlPubSubTypes.h"
#include "mqa/msg/ExplorationPubSubTypes.h"
#include "mqa/msg/JointTrajectoryPubSubTypes.h"
#include "mqa/msg/ObservationPubSubTypes.h"
#include "mqa/msg/PushActionPubSubTypes.h"
#include "mqa/msg/QuestionPubSubTypes.h"
#include "mqa/msg/SceneGraphPubSubTypes.h"
#include "mqa/msg/SimStatusPubSubTypes.h"

namespace mqa::cli {
namespace {

using Clock = std::chrono::steady_clock;

// The timeline events the DDS callbacks saw, per episode (the replies: EpisodeReplies).
class Recorder {
 public:
  void Event(const std::string& episode, const std::string& topic, int64_t t_ns) {
    const std::string stage = StageOfTopic(topic);
    std::lock_guard<std::mutex> lock(mutex_);
    if (!stage.empty()) events_[episode].push_back({t_ns, stage});
  }
  std::vector<TimelineEvent> EventsOf(const std::string& episode) {
    std::lock_guard<std::mutex> lock(mutex_);
    return events_[episode];
  }

 private:
  std::mutex mutex_;
  std::map<std::string, std::vector<TimelineEvent>> events_;
};

// A subscriber that records each message of `topic` as an event of its episode.
template <class PubSub, class Msg = typename PubSub::type>
std::unique_ptr<dds::Subscriber<PubSub>> Record(dds::Participant& p, std::string_view topic,
                                                Recorder& rec) {
  return std::make_unique<dds::Subscriber<PubSub>>(
      p, topic, [&rec, t = std::string(topic)](const Msg& m, const dds::ReceiveInfo& info) {
        rec.Event(m.episode_id(), t, info.source_timestamp_ns);
      });
}

struct Sample {
  std::string difficulty, episode, question, answer;
  bool ok = false;
  double reset_s = 0, ready_s = 0, answer_s = 0;
  uint32_t pushes = 0;
  std::map<std::string, double> stages;
};

const std::vector<std::string> kDefaultQuestions = {
    "Is there a key in the bin?", "How many pens are in the bin?",
    "Is there a pen under the notebook?", "What is under the clock?"};

}  // namespace

int RunBenchEpisodeCommand(const std::vector<std::string>& args) {
  CLI::App app{"mqa bench episode: question to answer over DDS, each component its own process",
               "mqa bench episode"};
  std::string launch_path, json_path;
  std::vector<std::string> difficulties = {"easy", "hard"};
  std::vector<std::string> questions = kDefaultQuestions;
  int scenes = 3;
  uint64_t seed = 100;
  uint32_t max_steps = 5;
  double timeout_s = 300;
  app.add_option("--launch", launch_path,
                 "start these components first (a launch file, e.g. deploy/launch/local.yaml)");
  app.add_option("--difficulty", difficulties, "easy and/or hard (repeat)")
      ->check(CLI::IsMember({"easy", "hard"}));
  app.add_option("--scenes", scenes, "scenes per difficulty")->check(CLI::Range(1, 10000));
  app.add_option("--seed", seed, "seed of the first scene (scene i: seed + i)");
  app.add_option("--question", questions, "questions asked on each scene (repeat)");
  app.add_option("--max-steps", max_steps, "push budget per question")->check(CLI::Range(0, 100));
  app.add_option("--timeout", timeout_s, "seconds to wait for a reset or an answer")
      ->check(CLI::Range(1.0, 86400.0));
  app.add_option("--json", json_path, "also write every sample and figure as JSON");
  if (const auto rc = ParseCommandLine(app, args)) return *rc;

  // The components, when asked to start them: `mqa launch FILE` in its own process.
  dds::ParticipantOptions po = dds::ParticipantOptions::Named("mqa-bench-episode");
  std::unique_ptr<LaunchedSystem> launched;
  if (!launch_path.empty()) {
    try {
      launched = std::make_unique<LaunchedSystem>(launch_path, "/tmp/mqa-bench-episode-launch.log");
    } catch (const std::invalid_argument& e) {
      std::fprintf(stderr, "mqa bench episode: %s\n", e.what());
      return 2;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "mqa bench episode: %s\n", e.what());
      return 3;
    }
    po.domain_id = launched->domain_id();
    std::fprintf(stderr, "bench episode: started `mqa launch %s` (domain %d, log %s)\n",
                 launch_path.c_str(), po.domain_id, launched->log_path().c_str());
  }
  const auto stop_launcher = [&] {
    if (launched) launched->Stop();
  };

  std::vector<Sample> samples;
  int unanswered = 0;
  {
    Recorder rec;
    EpisodeReplies replies;
    dds::Participant participant(po);
    // Every message on an answer's path, and the replies the bench waits for.
    auto s1 = Record<mqa::msg::ExplorationRequestPubSubType>(participant,
                                                             dds::topics::kExplorationRequest, rec);
    auto s2 = Record<mqa::msg::ExplorationStatusPubSubType>(participant,
                                                            dds::topics::kExplorationStatus, rec);
    auto s3 = Record<mqa::msg::PushActionPubSubType>(participant, dds::topics::kPushAction, rec);
    auto s4 = Record<mqa::msg::JointTrajectoryPubSubType>(participant,
                                                          dds::topics::kJointTrajectory, rec);
    auto s5 =
        Record<mqa::msg::ActionResultPubSubType>(participant, dds::topics::kActionResult, rec);
    auto s6 = Record<mqa::msg::ObservationPubSubType>(participant, dds::topics::kObservation, rec);
    auto s7 = Record<mqa::msg::DetectionsPubSubType>(participant, dds::topics::kDetections, rec);
    dds::Subscriber<mqa::msg::SceneGraphPubSubType> graphs(
        participant, dds::topics::kSceneGraph,
        [&](const mqa::msg::SceneGraph& g, const dds::ReceiveInfo& info) {
          rec.Event(g.episode_id(), std::string(dds::topics::kSceneGraph),
                    info.source_timestamp_ns);
          replies.Graph(g.episode_id(), g.step());
        });
    dds::Subscriber<mqa::msg::AnswerPubSubType> answers(
        participant, dds::topics::kAnswer,
        [&](const mqa::msg::Answer& a, const dds::ReceiveInfo& info) {
          rec.Event(a.episode_id(), std::string(dds::topics::kAnswer), info.source_timestamp_ns);
          replies.Answer(a);
        });
    dds::Subscriber<mqa::msg::SimStatusPubSubType> status(
        participant, dds::topics::kSimStatus,
        [&](const mqa::msg::SimStatus& s, const dds::ReceiveInfo&) {
          if (s.state() == mqa::msg::SIM_SETTLED) replies.Settled(s.episode_id(), true);
          if (s.state() == mqa::msg::SIM_ERROR) replies.Settled(s.episode_id(), false);
        });
    dds::Publisher<mqa::msg::EpisodeControlPubSubType> control(participant,
                                                               dds::topics::kEpisodeControl);
    dds::Publisher<mqa::msg::QuestionPubSubType> ask(participant, dds::topics::kQuestion);
    if (!control.WaitForSubscribers(1, timeout_s) || !ask.WaitForSubscribers(1, timeout_s)) {
      std::fprintf(stderr,
                   "mqa bench episode: no simulation or QA service on domain %d within %.0f s "
                   "(start them, or pass --launch deploy/launch/local.yaml)\n",
                   participant.domain_id(), timeout_s);
      stop_launcher();
      return 3;
    }

    // One fresh scene per question, so every question starts from a settled frame 0.
    const std::string run = std::to_string(getpid());
    for (const std::string& difficulty : difficulties) {
      for (int i = 0; i < scenes; ++i) {
        for (size_t j = 0; j < questions.size(); ++j) {
          Sample s;
          s.difficulty = difficulty;
          s.question = questions[j];
          s.episode = "bench-" + run + "-" + difficulty + "-s" + std::to_string(i) + "-q" +
                      std::to_string(j);
          mqa::msg::EpisodeControl reset;
          reset.episode_id(s.episode);
          reset.command(mqa::msg::EPISODE_RESET);
          reset.seed(seed + static_cast<uint64_t>(i));
          reset.difficulty(difficulty == "hard" ? mqa::msg::DIFFICULTY_HARD
                                                : mqa::msg::DIFFICULTY_EASY);
          const auto t0 = Clock::now();
          control.Publish(reset);
          const std::optional<bool> settled = replies.WaitSettled(s.episode, timeout_s);
          const auto t1 = Clock::now();
          const bool ready = settled && *settled && replies.WaitReady(s.episode, timeout_s);
          const auto t2 = Clock::now();
          s.reset_s = std::chrono::duration<double>(t1 - t0).count();
          s.ready_s = std::chrono::duration<double>(t2 - t1).count();
          if (!ready) {
            std::fprintf(stderr, "bench episode: %s: %s\n", s.episode.c_str(),
                         !settled    ? "the simulation did not settle"
                         : !*settled ? "the simulation reported an error"
                                     : "no scene graph of step 0");
            ++unanswered;
            samples.push_back(s);
            continue;
          }
          mqa::msg::Question q;
          q.question_id(s.episode + "-question");
          q.episode_id(s.episode);
          q.text(s.question);
          q.max_steps(max_steps);
          const int64_t asked_ns = WallNowNs();
          const auto t3 = Clock::now();
          ask.Publish(q);
          const std::optional<mqa::msg::Answer> a = replies.WaitAnswer(q.question_id(), timeout_s);
          s.answer_s = std::chrono::duration<double>(Clock::now() - t3).count();
          if (!a || a->status() != mqa::msg::ANSWER_STATUS_OK) {
            std::fprintf(stderr, "bench episode: %s: %s\n", s.episode.c_str(),
                         a ? a->error_message().c_str() : "no answer");
            ++unanswered;
          } else {
            s.ok = true;
            s.answer = a->answer_text();
            s.pushes = a->steps_used();
          }
          s.stages = AttributeGaps(asked_ns, rec.EventsOf(s.episode));
          std::fprintf(stderr, "bench episode: %s %d/%d \"%s\" -> %s in %.2f s, %u pushes\n",
                       difficulty.c_str(), i + 1, scenes, s.question.c_str(),
                       s.ok ? s.answer.c_str() : "-", s.answer_s, s.pushes);
          samples.push_back(s);
        }
      }
    }
  }
  stop_launcher();

  // Figures per difficulty.
  nlohmann::json js;
  for (const std::string& difficulty : difficulties) {
    std::vector<double> answer, reset, ready, pushes;
    std::map<std::string, std::vector<double>> stages;
    int n = 0;
    for (const Sample& s : samples) {
      if (s.difficulty != difficulty || !s.ok) continue;
      ++n;
      answer.push_back(s.answer_s);
      reset.push_back(s.reset_s);
      ready.push_back(s.ready_s);
      pushes.push_back(s.pushes);
      for (const auto& [stage, seconds] : s.stages) stages[stage];
    }
    if (n == 0) {
      std::printf("%s: no question answered\n", difficulty.c_str());
      continue;
    }
    for (const Sample& s : samples) {  // a stage a question never reached took 0 s in it
      if (s.difficulty != difficulty || !s.ok) continue;
      for (auto& [stage, v] : stages) {
        const auto it = s.stages.find(stage);
        v.push_back(it == s.stages.end() ? 0.0 : it->second);
      }
    }
    const double median = stats::Median(answer), p90 = stats::Percentile(answer, 0.9);
    const bool hard = difficulty == "hard";
    const bool met = hard ? (median <= 5.0 && p90 <= 8.0) : median <= 2.0;
    std::printf(
        "%s: %d questions answered; question -> answer median %.2f s, p90 %.2f s (target %s: "
        "%s); median pushes %.0f; reset %.2f s, frame 0 to graph %.2f s (medians)\n",
        difficulty.c_str(), n, median, p90, hard ? "median <= 5 s, p90 <= 8 s" : "median <= 2 s",
        met ? "met" : "not met", stats::Median(pushes), stats::Median(reset), stats::Median(ready));
    std::printf("  where the time goes (median s per question):");
    for (const auto& [stage, v] : stages) {
      std::printf("  %s %.3f", stage.c_str(), stats::Median(v));
      js[difficulty]["stages_median_s"][stage] = stats::Median(v);
    }
    std::printf("\n");
    js[difficulty]["answered"] = n;
    js[difficulty]["answer_median_s"] = median;
    js[difficulty]["answer_p90_s"] = p90;
    js[difficulty]["target_met"] = met;
    js[difficulty]["reset_median_s"] = stats::Median(reset);
    js[difficulty]["ready_median_s"] = stats::Median(ready);
    js[difficulty]["pushes_median"] = stats::Median(pushes);
  }
  if (!json_path.empty()) {
    for (const Sample& s : samples) {
      js["samples"].push_back({{"difficulty", s.difficulty},
                               {"episode", s.episode},
                               {"question", s.question},
                               {"answer", s.answer},
                               {"ok", s.ok},
                               {"answer_s", s.answer_s},
                               {"reset_s", s.reset_s},
                               {"ready_s", s.ready_s},
                               {"pushes", s.pushes},
                               {"stages_s", s.stages}});
    }
    std::ofstream(json_path) << js.dump(2) << "\n";
    std::printf("written: %s\n", json_path.c_str());
  }
  if (unanswered > 0) {
    std::printf("%d of %zu questions got no answer\n", unanswered, samples.size());
    return 1;
  }
  return 0;
}

}  // namespace mqa::cli
