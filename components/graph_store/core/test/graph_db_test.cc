// GraphDb: round trip, listing, reopen after the writer is destroyed, readers
// beside the writer, and a writer killed with SIGKILL mid-run loses no
// committed step.

#include "components/graph_store/core/graph_db.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <string>

namespace mqa::graph_store {
namespace {

namespace fs = std::filesystem;
using graph::SceneGraph;

// A fresh directory per test under the build tree's working directory.
fs::path TempDir(const std::string& name) {
  const fs::path dir = fs::current_path() / "graph_db_test" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// A deterministic graph for (episode, step): step + 1 nodes, one edge per pair of neighbours.
SceneGraph MakeGraph(const std::string& episode, int step) {
  SceneGraph g;
  g.episode_id = episode;
  g.step = step;
  for (int i = 0; i <= step % 7; ++i) {
    graph::Node n;
    n.id = i + 1;
    n.category = i % 2 ? "cup" : "book";
    n.bbox = graph::BoxPx{1.0 * i, 2.0 * step, 10, 12};
    n.visible_fraction = 0.5;
    n.last_step = step;
    n.visible_now = true;
    g.nodes.push_back(n);
    if (i > 0) g.edges.push_back(graph::Edge{i, i + 1, graph::Relation::kNearby, step});
  }
  return g;
}

TEST(GraphDbTest, RoundTripAndListing) {
  const std::string path = (TempDir("round_trip") / "graph.sqlite").string();
  GraphDb db(path);
  EXPECT_EQ(db.schema_version(), kGraphDbSchemaVersion);
  EXPECT_FALSE(db.LoadLatest().has_value());
  for (int step = 0; step < 4; ++step) db.WriteStep(MakeGraph("a", step), 1000 + step);
  for (int step = 0; step < 2; ++step) db.WriteStep(MakeGraph("b", step), 2000 + step);
  EXPECT_EQ(db.LoadStep("a", 2), MakeGraph("a", 2));
  EXPECT_FALSE(db.LoadStep("a", 9).has_value());
  EXPECT_EQ(db.LoadLatest("a"), MakeGraph("a", 3));
  EXPECT_EQ(db.LoadLatest(), MakeGraph("b", 1));
  const std::vector<EpisodeSummary> episodes = db.ListEpisodes();
  ASSERT_EQ(episodes.size(), 2u);
  EXPECT_EQ(episodes[0].episode_id, "a");
  EXPECT_EQ(episodes[0].steps, 4);
  EXPECT_EQ(episodes[0].last_step, 3);
  EXPECT_EQ(episodes[0].node_count, 4);
  EXPECT_EQ(episodes[1].episode_id, "b");
  EXPECT_EQ(episodes[1].node_count, 2);
  EXPECT_EQ(episodes[1].last_written_unix_ns, 2001);
  const std::vector<StepSummary> steps = db.ListSteps("a");
  ASSERT_EQ(steps.size(), 4u);
  EXPECT_EQ(steps[3].step, 3);
  EXPECT_EQ(steps[3].edge_count, 3);
  // Rewriting a step replaces it and makes it the latest written.
  SceneGraph changed = MakeGraph("a", 1);
  changed.nodes[0].category = "ball";
  db.WriteStep(changed, 3000);
  EXPECT_EQ(db.LoadStep("a", 1), changed);
  EXPECT_EQ(db.LoadLatest(), changed);
  EXPECT_EQ(db.ListSteps("a").size(), 4u);
  // A step-0 graph is a reset under the same id: the episode starts afresh.
  db.WriteStep(MakeGraph("a", 0), 4000);
  ASSERT_EQ(db.ListSteps("a").size(), 1u);
  EXPECT_EQ(db.LoadLatest("a"), MakeGraph("a", 0));
  EXPECT_FALSE(db.LoadStep("a", 3).has_value());
  EXPECT_EQ(db.ListSteps("b").size(), 2u);  // other episodes untouched
  EXPECT_THROW(db.WriteStep(MakeGraph("", 0), 0), std::invalid_argument);
}

TEST(GraphDbTest, ReopenAfterTheWriterIsDestroyed) {
  const std::string path = (TempDir("reopen") / "graph.sqlite").string();
  {
    GraphDb db(path);
    for (int step = 0; step < 5; ++step) db.WriteStep(MakeGraph("e", step), step);
  }  // destroyed without any explicit close
  GraphDb again(path);
  EXPECT_EQ(again.ListSteps("e").size(), 5u);
  EXPECT_EQ(again.LoadLatest(), MakeGraph("e", 4));
  again.WriteStep(MakeGraph("e", 5), 5);
  EXPECT_EQ(again.LoadLatest("e"), MakeGraph("e", 5));
}

TEST(GraphDbTest, ReadersBesideTheWriter) {
  const std::string path = (TempDir("readers") / "graph.sqlite").string();
  EXPECT_THROW(GraphDb(path, GraphDb::Mode::kReadOnly), std::runtime_error);  // no file yet
  GraphDb writer(path);
  writer.WriteStep(MakeGraph("r", 0), 0);
  GraphDb reader(path, GraphDb::Mode::kReadOnly);
  EXPECT_TRUE(reader.read_only());
  EXPECT_EQ(reader.LoadLatest(), MakeGraph("r", 0));
  // The writer goes on while the reader is open, and the reader sees the new step.
  writer.WriteStep(MakeGraph("r", 1), 1);
  EXPECT_EQ(reader.LoadLatest(), MakeGraph("r", 1));
  EXPECT_THROW(reader.WriteStep(MakeGraph("r", 2), 2), std::runtime_error);
  EXPECT_EQ(writer.ListSteps("r").size(), 2u);
}

TEST(GraphDbTest, SigkillDuringWritesLosesNoCommittedStep) {
  const std::string path = (TempDir("sigkill") / "graph.sqlite").string();
  int pipe_fd[2];
  ASSERT_EQ(pipe(pipe_fd), 0);
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    // Child: write steps forever, reporting each committed one on the pipe.
    close(pipe_fd[0]);
    try {
      GraphDb db(path);
      for (int step = 0;; ++step) {
        db.WriteStep(MakeGraph("kill", step), step);
        if (write(pipe_fd[1], &step, sizeof step) != sizeof step) _exit(3);
      }
    } catch (...) {
      _exit(2);
    }
  }
  close(pipe_fd[1]);
  // Parent: wait for 40 acknowledged commits, then kill the child mid-run.
  int acked = -1;
  for (int got = 0; got < 40;) {
    int step = 0;
    const ssize_t n = read(pipe_fd[0], &step, sizeof step);
    ASSERT_EQ(n, static_cast<ssize_t>(sizeof step)) << "the writer died early";
    acked = step;
    ++got;
  }
  ASSERT_EQ(kill(child, SIGKILL), 0);
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL);
  close(pipe_fd[0]);
  // Every acknowledged step is there, contiguous and intact.
  GraphDb db(path);
  const std::vector<StepSummary> steps = db.ListSteps("kill");
  ASSERT_GE(static_cast<int>(steps.size()), acked + 1);
  for (size_t i = 0; i < steps.size(); ++i) {
    EXPECT_EQ(steps[i].step, static_cast<int>(i));
    EXPECT_EQ(db.LoadStep("kill", static_cast<int>(i)), MakeGraph("kill", static_cast<int>(i)));
  }
  // And the store goes on after the crash.
  const int next = static_cast<int>(steps.size());
  db.WriteStep(MakeGraph("kill", next), next);
  EXPECT_EQ(db.LoadLatest(), MakeGraph("kill", next));
}

}  // namespace
}  // namespace mqa::graph_store
