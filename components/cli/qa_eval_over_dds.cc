#include "components/cli/qa_eval_over_dds.h"

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <memory>
#include <optional>

#include "components/cli/episode_replies.h"
#include "components/cli/launched_system.h"
#include "components/common/dds/publisher.h"
#include "components/common/dds/subscriber.h"
#include "mqa/msg/AnswerPubSubTypes.h"
#include "mqa/msg/EpisodeControlPubSubTypes.h"
#include "mqa/msg/QuestionPubSubTypes.h"
#include "mqa/msg/SceneGraphPubSubTypes.h"
#include "mqa/msg/SimStatusPubSubTypes.h"

namespace mqa::cli {

eval::QaEvalReport RunQaEvalOverDds(const std::string& data_dir, const eval::QaEvalOptions& options,
                                    const OverDdsOptions& over_dds,
                                    const eval::Progress& progress) {
  if (options.max_steps < 0) throw std::invalid_argument("--max-steps must be >= 0");
  eval::QaEvalReport report;
  report.options = options;
  report.data_dir = data_dir;
  const std::vector<eval::QaEpisodeSpec> specs =
      eval::ReadQaEpisodes(data_dir, options.limit, &report.difficulty);

  // The components: launched here, or already running on the domain.
  dds::ParticipantOptions po = dds::ParticipantOptions::Named("mqa-eval-qa");
  std::unique_ptr<LaunchedSystem> launched;
  if (!over_dds.launch.empty()) {
    launched = std::make_unique<LaunchedSystem>(over_dds.launch, "/tmp/mqa-eval-qa-launch.log");
    po.domain_id = launched->domain_id();
    report.over_dds = over_dds.launch;
  }
  {
    dds::Participant participant(po);
    if (report.over_dds.empty()) {
      report.over_dds = "the system running on domain " + std::to_string(participant.domain_id());
    }
    EpisodeReplies replies;
    dds::Subscriber<mqa::msg::SimStatusPubSubType> status(
        participant, dds::topics::kSimStatus,
        [&](const mqa::msg::SimStatus& s, const dds::ReceiveInfo&) {
          if (s.state() == mqa::msg::SIM_SETTLED) replies.Settled(s.episode_id(), true);
          if (s.state() == mqa::msg::SIM_ERROR) replies.Settled(s.episode_id(), false);
        });
    dds::Subscriber<mqa::msg::SceneGraphPubSubType> graphs(
        participant, dds::topics::kSceneGraph,
        [&](const mqa::msg::SceneGraph& g, const dds::ReceiveInfo&) {
          replies.Graph(g.episode_id(), g.step());
        });
    dds::Subscriber<mqa::msg::AnswerPubSubType> answers(
        participant, dds::topics::kAnswer,
        [&](const mqa::msg::Answer& a, const dds::ReceiveInfo&) { replies.Answer(a); });
    dds::Publisher<mqa::msg::EpisodeControlPubSubType> control(participant,
                                                               dds::topics::kEpisodeControl);
    dds::Publisher<mqa::msg::QuestionPubSubType> ask(participant, dds::topics::kQuestion);
    if (!control.WaitForSubscribers(1, over_dds.timeout_s) ||
        !ask.WaitForSubscribers(1, over_dds.timeout_s)) {
      throw NoSystemError("no simulation or QA service on domain " +
                          std::to_string(participant.domain_id()) + " within " +
                          std::to_string(static_cast<int>(over_dds.timeout_s)) +
                          " s (start them, or pass --launch deploy/launch/local.yaml)");
    }

    // One reset per episode: every question starts from its own settled frame 0. Episode ids
    // are new in every run, even in one process: the status and graph of an episode are
    // latest-state (transient local), so a reused id would find the last run's settled frame
    // and its graph at once, and the question would be asked before the reset.
    static std::atomic<int> runs{0};
    const std::string run = "eval-" + std::to_string(getpid()) + "-" + std::to_string(runs++) + "-";
    int done = 0;
    for (const eval::QaEpisodeSpec& spec : specs) {
      eval::EpisodeResult r = eval::ResultOf(spec);
      const std::string episode = run + spec.id;
      mqa::msg::EpisodeControl reset;
      reset.episode_id(episode);
      reset.command(mqa::msg::EPISODE_RESET);
      reset.seed(spec.scene_seed);
      reset.difficulty(spec.difficulty == "hard" ? mqa::msg::DIFFICULTY_HARD
                                                 : mqa::msg::DIFFICULTY_EASY);
      control.Publish(reset);
      const std::optional<bool> settled = replies.WaitSettled(episode, over_dds.timeout_s);
      if (!settled || !*settled) {
        r.error =
            settled ? "the simulation reported an error on reset" : "the simulation did not settle";
      } else if (!replies.WaitReady(episode, over_dds.timeout_s)) {
        r.error = "no scene graph of step 0";
      } else {
        mqa::msg::Question q;
        q.question_id(episode + "-q");
        q.episode_id(episode);
        q.text(spec.question.text);
        q.max_steps(static_cast<uint32_t>(options.max_steps));
        ask.Publish(q);
        const std::optional<mqa::msg::Answer> a =
            replies.WaitAnswer(q.question_id(), over_dds.timeout_s);
        if (!a) {
          r.error = "no answer";
        } else if (a->status() != mqa::msg::ANSWER_STATUS_OK) {
          r.error = a->error_message().empty() ? "ERROR answer" : a->error_message();
        } else {
          r.answer = a->answer_text();
          r.pushes = static_cast<int>(a->steps_used());
          r.evidence.assign(a->evidence_object_ids().begin(), a->evidence_object_ids().end());
        }
      }
      r.correct = r.error.empty() && r.answer == r.truth;
      report.episodes.push_back(std::move(r));
      if (progress) progress(++done, static_cast<int>(specs.size()));
    }
  }
  eval::ScoreReport(report);
  return report;
}

}  // namespace mqa::cli
