#pragma once
// The graph store's SQLite database: every step of every episode's dynamic
// scene graph, written one transaction per step, readable while it is written.
// A thin RAII wrapper over the sqlite3 C API (Debian libsqlite3-dev). Pure C++.
//
// Schema, version 1 (table `schema_version` holds the single row {version}):
//   schema_version(version INTEGER NOT NULL)
//   episodes(episode_id TEXT PRIMARY KEY, created_unix_ns INTEGER NOT NULL)
//   steps(seq INTEGER PRIMARY KEY AUTOINCREMENT,          -- write order
//         episode_id TEXT NOT NULL REFERENCES episodes,
//         step INTEGER NOT NULL, graph_json TEXT NOT NULL, -- graph::ToJson
//         node_count INTEGER NOT NULL, edge_count INTEGER NOT NULL,
//         written_unix_ns INTEGER NOT NULL, UNIQUE(episode_id, step))
// Rewriting an (episode, step) replaces it (and makes it the latest written).
//
// Durability: journal_mode=WAL, synchronous=NORMAL (or FULL with
// fsync_each_step): a committed step survives the process being killed at any
// moment (SIGKILL); with NORMAL, a power cut may lose the last few commits.
// Readers (kReadOnly: the CLI) never block the writer and see whole steps only.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "components/common/scene_graph/scene_graph.h"

struct sqlite3;

namespace mqa::graph_store {

inline constexpr int kGraphDbSchemaVersion = 1;

struct EpisodeSummary {
  std::string episode_id;
  int steps = 0;  // stored steps
  int first_step = 0;
  int last_step = 0;
  int node_count = 0;  // nodes at the last step
  int64_t last_written_unix_ns = 0;
};

struct StepSummary {
  int step = 0;
  int node_count = 0;
  int edge_count = 0;
  int64_t written_unix_ns = 0;
};

class GraphDb {
 public:
  enum class Mode { kReadWrite, kReadOnly };

  // kReadWrite creates the file and schema when absent (not its directory);
  // kReadOnly needs an existing database. Throws std::runtime_error (with the
  // path and SQLite's message) when it cannot open, or for another schema version.
  explicit GraphDb(const std::string& path, Mode mode = Mode::kReadWrite,
                   bool fsync_each_step = false);
  ~GraphDb();
  GraphDb(GraphDb&&) noexcept;
  GraphDb& operator=(GraphDb&&) noexcept;
  GraphDb(const GraphDb&) = delete;
  GraphDb& operator=(const GraphDb&) = delete;

  // One transaction: the episode (when new) and the step. Throws
  // std::runtime_error in read-only mode or on an SQLite error (nothing written),
  // std::invalid_argument for an empty episode id or a negative step.
  // A step-0 graph replaces the whole episode (the scene was reset under the same id).
  void WriteStep(const graph::SceneGraph& graph, int64_t written_unix_ns);

  // Episodes by first write, with their step counts and node counts.
  std::vector<EpisodeSummary> ListEpisodes() const;
  std::vector<StepSummary> ListSteps(const std::string& episode_id) const;
  std::optional<graph::SceneGraph> LoadStep(const std::string& episode_id, int step) const;
  // The highest step of an episode.
  std::optional<graph::SceneGraph> LoadLatest(const std::string& episode_id) const;
  // The step written last, of any episode.
  std::optional<graph::SceneGraph> LoadLatest() const;

  int schema_version() const;
  const std::string& path() const { return path_; }
  bool read_only() const { return mode_ == Mode::kReadOnly; }

 private:
  struct Closer {
    void operator()(sqlite3* db) const;
  };
  void Exec(const char* sql) const;

  std::string path_;
  Mode mode_ = Mode::kReadWrite;
  std::unique_ptr<sqlite3, Closer> db_;
};

}  // namespace mqa::graph_store
