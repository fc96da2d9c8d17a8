// The whole system answering over DDS, every component its own process: sim,
// ur_driver, perception (ground-truth backend), graph_store, planner (graph) and
// qa. A seeded easy scene is reset; questions go in on rt/mqa/question and the
// answers that come back on rt/mqa/answer are checked against the simulator's
// truth of the first frame (the test may read the truth; no component does,
// except the ground-truth perception backend).

#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include "components/common/dds/publisher.h"
#include "components/common/dds/subscriber.h"
#include "mqa/msg/AnswerPubSubTypes.h"
#include "mqa/msg/ComponentHealthPubSubTypes.h"
#include "mqa/msg/DetectionsPubSubTypes.h"
#include "mqa/msg/QuestionPubSubTypes.h"
#include "mqa/msg/SceneGraphPubSubTypes.h"
#include "tests/cell_client.h"
#include "tests/system_test_helpers.h"

namespace mqa {
namespace {

using systest::Latest;
using systest::Process;
using systest::ShippedConfigWith;
using systest::Source;

mqa::msg::Question Ask(const std::string& id, const std::string& text, uint32_t max_steps) {
  mqa::msg::Question q;
  q.episode_id("e2e");
  q.question_id(id);
  q.text(text);
  q.max_steps(max_steps);
  return q;
}

// What reached this test along sim -> perception -> graph store, and each component's last
// health: where the chain broke when a graph does not come.
std::string DescribeChain(systest::CellClient& cell, Latest<mqa::msg::Detections>& detections,
                          Latest<mqa::msg::SceneGraph>& graphs,
                          Latest<mqa::msg::ComponentHealth>& health) {
  std::ostringstream out;
  const auto step_of = [](const auto& v) {
    return v.empty() ? std::string("none")
                     : "'" + v.back().episode_id() + "' step " + std::to_string(v.back().step());
  };
  const auto obs = cell.observations.All();
  const auto truths = cell.truths.All();
  const auto dets = detections.All();
  const auto gs = graphs.All();
  out << "observations " << obs.size() << " (last " << step_of(obs) << "), truths " << truths.size()
      << " (last " << step_of(truths) << "), detections " << dets.size() << " (last "
      << step_of(dets) << "), graphs " << gs.size() << " (last " << step_of(gs) << ")\n";
  std::map<std::string, mqa::msg::ComponentHealth> last;
  for (const auto& h : health.All()) last[h.component_name()] = h;
  for (const auto& [name, h] : last) {
    out << "  " << name << ": state " << int(h.state()) << " in " << h.messages_in() << " out "
        << h.messages_out() << " errors " << h.errors() << " '" << h.message() << "'\n";
  }
  return out.str();
}

TEST(QaSystemTest, AnswersQuestionsOverDdsAgainstTheTruth) {
  setenv("MQA_DOMAIN_ID", "78", 1);
  const std::filesystem::path data =
      std::filesystem::temp_directory_path() / ("mqa_qa_system_" + std::to_string(getpid()));
  std::filesystem::remove_all(data);
  std::filesystem::create_directories(data);
  const std::string store_config = (data / "graph_store.yaml").string();
  std::ofstream(store_config) << "graph_store:\n  data_dir: " << data.string() << "\n";

  systest::CellClient cell("asker");
  Latest<mqa::msg::Answer> answers;
  Latest<mqa::msg::SceneGraph> graphs;
  dds::Subscriber<mqa::msg::AnswerPubSubType> answer_sub(
      cell.participant, dds::topics::kAnswer,
      [&](const mqa::msg::Answer& a, const dds::ReceiveInfo&) { answers.Set(a); });
  dds::Subscriber<mqa::msg::SceneGraphPubSubType> graph_sub(
      cell.participant, dds::topics::kSceneGraph,
      [&](const mqa::msg::SceneGraph& g, const dds::ReceiveInfo&) { graphs.Set(g); });
  dds::Publisher<mqa::msg::QuestionPubSubType> ask(cell.participant, dds::topics::kQuestion);
  Latest<mqa::msg::Detections> detections;
  Latest<mqa::msg::ComponentHealth> health;
  dds::Subscriber<mqa::msg::DetectionsPubSubType> detections_sub(
      cell.participant, dds::topics::kDetections,
      [&](const mqa::msg::Detections& d, const dds::ReceiveInfo&) { detections.Set(d); });
  dds::Subscriber<mqa::msg::ComponentHealthPubSubType> health_sub(
      cell.participant, dds::topics::kHealth,
      [&](const mqa::msg::ComponentHealth& h, const dds::ReceiveInfo&) { health.Set(h); });

  Process sim("mqa-sim-node", {"--config", Source("deploy/sim.yaml")});
  Process driver("mqa-ur-driver-node", {"--config", Source("deploy/ur_driver.yaml")});
  // The shipped files with the ground-truth backend and the graph planner: the answers are
  // checked against the truth (the learned parts are measured by the evaluations).
  const std::string perception_config = ShippedConfigWith(
      "deploy/perception.yaml", "  backend: ", "  backend: ground-truth", data / "perception.yaml");
  const std::string planner_config = ShippedConfigWith(
      "deploy/planner.yaml", "  default: ", "  default: graph", data / "planner.yaml");
  Process perception("mqa-perception-node", {"--config", perception_config});
  Process store("mqa-graph-store-node", {"--config", store_config});
  Process planner("mqa-planner-node", {"--config", planner_config});
  Process qa("mqa-qa-node", {"--config", Source("deploy/qa.yaml")});
  ASSERT_TRUE(cell.control.WaitForSubscribers(1, 60.0));
  ASSERT_TRUE(ask.WaitForSubscribers(1, 60.0));

  // A seeded easy scene; its first frame's truth is what the answers are checked against.
  auto truth = cell.Reset("e2e", 3, mqa::msg::DIFFICULTY_EASY);
  ASSERT_TRUE(truth.has_value()) << DescribeChain(cell, detections, graphs, health);
  auto graph0 = graphs.WaitFor(
      [](const mqa::msg::SceneGraph& g) { return g.episode_id() == "e2e" && g.step() == 0; }, 60);
  ASSERT_TRUE(graph0.has_value()) << DescribeChain(cell, detections, graphs, health);

  // A category whose every instance shows at least half in the first frame: COUNT must be
  // exact whatever the planner does. And one the catalogue has but the scene lacks.
  std::map<std::string, int> count, fully_seen;
  for (const auto& o : truth->objects()) {
    count[o.category()]++;
    if (o.visible_fraction() >= 0.5) fully_seen[o.category()]++;
  }
  std::string counted;
  for (const auto& [category, n] : count) {
    if (fully_seen[category] == n && (counted.empty() || n > count[counted])) counted = category;
  }
  ASSERT_FALSE(counted.empty());
  std::string absent;
  for (const std::string c : {"key", "pen", "clock", "calculator", "wallet", "mouse"}) {
    if (count.count(c) == 0) {
      absent = c;
      break;
    }
  }
  ASSERT_FALSE(absent.empty());

  // Two questions in flight at once, and a malformed one: every one is answered.
  const std::string plural = counted == "scissors" ? "pairs of scissors" : counted + "s";
  ask.Publish(Ask("q-count", "How many " + plural + " are in the bin?", 2));
  ask.Publish(Ask("q-absent", "is there a " + absent + " in the bin", 1));
  ask.Publish(Ask("q-bad", "Wie viele Stifte?", 5));
  auto bad =
      answers.WaitFor([](const mqa::msg::Answer& a) { return a.question_id() == "q-bad"; }, 60);
  ASSERT_TRUE(bad.has_value());
  EXPECT_EQ(bad->status(), mqa::msg::ANSWER_STATUS_ERROR);
  EXPECT_FALSE(bad->error_message().empty());

  auto c =
      answers.WaitFor([](const mqa::msg::Answer& a) { return a.question_id() == "q-count"; }, 300);
  ASSERT_TRUE(c.has_value());
  ASSERT_EQ(c->status(), mqa::msg::ANSWER_STATUS_OK) << c->error_message();
  EXPECT_EQ(c->question_type(), "COUNT");
  EXPECT_EQ(c->answer_text(), std::to_string(count[counted])) << counted;
  EXPECT_EQ(c->evidence_object_ids().size(), static_cast<size_t>(count[counted]));
  EXPECT_LE(c->steps_used(), 2u);

  auto e =
      answers.WaitFor([](const mqa::msg::Answer& a) { return a.question_id() == "q-absent"; }, 300);
  ASSERT_TRUE(e.has_value());
  ASSERT_EQ(e->status(), mqa::msg::ANSWER_STATUS_OK) << e->error_message();
  EXPECT_EQ(e->question_type(), "EXIST");
  EXPECT_EQ(e->answer_text(), "no");

  // Every component lived through it, and stops cleanly.
  for (Process* proc : {&qa, &planner, &store, &perception, &driver, &sim}) {
    EXPECT_TRUE(proc->Alive());
    EXPECT_EQ(proc->Stop(), 0);
  }
  std::filesystem::remove_all(data);
}

}  // namespace
}  // namespace mqa
