#include "components/cli/ask_command.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>

#include "components/cli/cli11_parse.h"
#include "components/cli/mailbox.h"
#include "components/cli/wall_clock.h"
#include "components/cli/wire_format.h"
#include "components/common/dds/publisher.h"
#include "components/common/dds/subscriber.h"
#include "mqa/msg/ActionResultPubSubTypes.h"
#include "mqa/msg/AnswerPubSubTypes.h"
#include "mqa/msg/ExplorationPubSubTypes.h"
#include "mqa/msg/PushActionPubSubTypes.h"
#include "mqa/msg/QuestionPubSubTypes.h"
#include "mqa/msg/SceneGraphPubSubTypes.h"

namespace mqa::cli {

namespace {
// Unique per process and call; not random (nothing depends on its value).
std::string MakeQuestionId() {
  const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(
                      std::chrono::system_clock::now().time_since_epoch())
                      .count();
  return "q-" + std::to_string(getpid()) + "-" + std::to_string(ns);
}
}  // namespace

int RunAskCommand(const std::vector<std::string>& raw) {
  CLI::App app{"mqa ask: ask the QA service a question and print its answer", "mqa ask"};
  std::string text, episode;
  double timeout_s = 60.0;
  uint32_t max_steps = 5;
  bool json = false, watch = false;
  app.add_option("QUESTION", text, "the question, quoted: \"Is there a key in the bin?\"")
      ->required();
  app.add_option("--timeout", timeout_s, "seconds to wait for the answer")
      ->check(CLI::Range(0.0, 86400.0));
  app.add_option("--episode", episode, "the episode to ask about (default: the current one)");
  app.add_option("--max-steps", max_steps, "push budget")->check(CLI::Range(0, 100));
  app.add_flag("--watch", watch, "print the exploration as it happens (stderr)");
  app.add_flag("--json", json, "print the answer as JSON");
  if (const auto rc = ParseCommandLine(app, raw)) return *rc;
  if (text.find_first_not_of(" \t\r\n") == std::string::npos) {
    std::fprintf(stderr, "mqa ask: the question is empty; try \"Is there a key in the bin?\"\n");
    return 2;
  }

  mqa::msg::Question question;
  question.question_id(MakeQuestionId());
  question.episode_id(episode);
  question.text(text);
  question.max_steps(max_steps);

  // Listen for our answer before asking, so it cannot be missed.
  Mailbox<mqa::msg::Answer> mailbox;
  dds::ParticipantOptions o;
  o.name = "mqa-ask";
  dds::Participant participant(o);
  dds::Subscriber<mqa::msg::AnswerPubSubType> sub(
      participant, dds::topics::kAnswer, [&](const mqa::msg::Answer& a, const dds::ReceiveInfo&) {
        if (a.question_id() == question.question_id()) mailbox.Put(a);
      });
  dds::Publisher<mqa::msg::QuestionPubSubType> pub(participant, dds::topics::kQuestion);

  // --watch: the exploration as it happens (statuses, pushes, results, graph sizes), on stderr.
  std::unique_ptr<dds::Subscriber<mqa::msg::ExplorationStatusPubSubType>> status_sub;
  std::unique_ptr<dds::Subscriber<mqa::msg::PushActionPubSubType>> push_sub;
  std::unique_ptr<dds::Subscriber<mqa::msg::ActionResultPubSubType>> result_sub;
  std::unique_ptr<dds::Subscriber<mqa::msg::SceneGraphPubSubType>> graph_sub;
  if (watch) {
    static const char* kStates[] = {"QUEUED", "EXPLORING", "DONE", "FAILED"};
    status_sub = std::make_unique<dds::Subscriber<mqa::msg::ExplorationStatusPubSubType>>(
        participant, dds::topics::kExplorationStatus,
        [&](const mqa::msg::ExplorationStatus& st, const dds::ReceiveInfo&) {
          if (st.question_id() != question.question_id()) return;
          std::fprintf(stderr, "  [%s] step %u, %u pushes: %s\n",
                       st.state() < 4 ? kStates[st.state()] : "?", st.step(), st.pushes_used(),
                       st.reason().c_str());
        });
    push_sub = std::make_unique<dds::Subscriber<mqa::msg::PushActionPubSubType>>(
        participant, dds::topics::kPushAction,
        [&](const mqa::msg::PushAction& a, const dds::ReceiveInfo&) {
          std::fprintf(stderr, "  push: cell (%d, %d) direction %d -> step %u\n", a.grid_x(),
                       a.grid_y(), a.direction(), a.step());
        });
    result_sub = std::make_unique<dds::Subscriber<mqa::msg::ActionResultPubSubType>>(
        participant, dds::topics::kActionResult,
        [&, asked_ns = WallNowNs()](const mqa::msg::ActionResult& r, const dds::ReceiveInfo& i) {
          // Results are kept for late readers: skip those written before this question.
          if (i.source_timestamp_ns < asked_ns) return;
          if (!r.accepted()) std::fprintf(stderr, "  push refused: %s\n", r.reason().c_str());
        });
    graph_sub = std::make_unique<dds::Subscriber<mqa::msg::SceneGraphPubSubType>>(
        participant, dds::topics::kSceneGraph,
        [&](const mqa::msg::SceneGraph& g, const dds::ReceiveInfo&) {
          std::fprintf(stderr, "  graph: episode %s step %u: %zu nodes, %zu edges\n",
                       g.episode_id().c_str(), g.step(), g.nodes().size(), g.edges().size());
        });
  }

  // Reliable, volatile: a QA service must be matched before the question is sent.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  if (!pub.WaitForSubscribers(1, timeout_s)) {
    std::fprintf(stderr,
                 "mqa ask: no answer within %.1f s: no QA service subscribes to %s on domain %d "
                 "(start it, e.g. ./deploy/demo.sh, or check MQA_DOMAIN_ID)\n",
                 timeout_s, std::string(dds::topics::kQuestion).c_str(), participant.domain_id());
    return 3;
  }
  pub.Publish(question);
  const double left_s =
      std::chrono::duration<double>(deadline - std::chrono::steady_clock::now()).count();
  const std::optional<mqa::msg::Answer> answer = mailbox.WaitFor(std::max(0.0, left_s));
  if (!answer) {
    std::fprintf(stderr,
                 "mqa ask: no answer to %s within %.1f s (the QA service is matched but "
                 "did not answer)\n",
                 question.question_id().c_str(), timeout_s);
    return 3;
  }
  std::string evidence;
  for (int32_t id : answer->evidence_object_ids()) {
    evidence += (evidence.empty() ? "" : ", ") + std::to_string(id);
  }
  const bool ok = answer->status() == mqa::msg::ANSWER_STATUS_OK;
  if (json) {
    nlohmann::json j = {{"question_id", answer->question_id()},
                        {"episode_id", answer->episode_id()},
                        {"status", ok ? "OK" : "ERROR"},
                        {"type", answer->question_type()},
                        {"program", answer->program()},
                        {"answer", answer->answer_text()},
                        {"steps", answer->steps_used()},
                        {"graph_step", answer->graph_step()},
                        {"evidence", answer->evidence_object_ids()},
                        {"note", answer->note()},
                        {"error", answer->error_message()}};
    if (answer->exist_checked()) {
      j["exist"] = {{"bfs", answer->exist_by_bfs()},
                    {"lookup", answer->exist_by_lookup()},
                    {"key_node", answer->key_node_id()}};
    }
    std::printf("%s\n", j.dump().c_str());
  } else if (ok) {
    std::printf("%s\n", answer->answer_text().c_str());
    std::fprintf(
        stderr, "(%s, %u pushes, graph step %u, evidence: scene-graph nodes [%s])\n",
        answer->program().empty() ? answer->question_type().c_str() : answer->program().c_str(),
        answer->steps_used(), answer->graph_step(), evidence.c_str());
    if (!answer->note().empty()) std::fprintf(stderr, "note: %s\n", answer->note().c_str());
    if (answer->exist_checked() && answer->exist_by_bfs() != answer->exist_by_lookup()) {
      std::fprintf(stderr,
                   "EXIST: the paper's breadth-first search from key node %d says %s, the "
                   "lookup says %s (the answer)\n",
                   answer->key_node_id(), answer->exist_by_bfs() ? "yes" : "no",
                   answer->exist_by_lookup() ? "yes" : "no");
    }
  } else {
    std::fprintf(stderr, "mqa ask: error: %s\n", answer->error_message().c_str());
  }
  return answer->status() == mqa::msg::ANSWER_STATUS_OK ? 0 : 1;
}

}  // namespace mqa::cli
