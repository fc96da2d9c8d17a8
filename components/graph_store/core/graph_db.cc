#include "components/graph_store/core/graph_db.h"

#include <sqlite3.h>

#include <stdexcept>
#include <utility>

namespace mqa::graph_store {

namespace {

// ---- RAII over sqlite3_stmt --------------------------------------------------------

class Statement {
 public:
  Statement(sqlite3* db, const char* sql) : db_(db) {
    if (sqlite3_prepare_v2(db, sql, -1, &stmt_, nullptr) != SQLITE_OK) {
      throw std::runtime_error(std::string("graph db: prepare failed: ") + sqlite3_errmsg(db));
    }
  }
  ~Statement() { sqlite3_finalize(stmt_); }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;

  Statement& Bind(int index, const std::string& text) {
    Check(sqlite3_bind_text(stmt_, index, text.data(), static_cast<int>(text.size()),
                            SQLITE_TRANSIENT));
    return *this;
  }
  Statement& Bind(int index, int64_t value) {
    Check(sqlite3_bind_int64(stmt_, index, value));
    return *this;
  }
  // True while a row is available.
  bool Step() {
    const int rc = sqlite3_step(stmt_);
    if (rc == SQLITE_ROW) return true;
    if (rc == SQLITE_DONE) return false;
    throw std::runtime_error(std::string("graph db: ") + sqlite3_errmsg(db_));
  }
  int64_t Int(int column) const { return sqlite3_column_int64(stmt_, column); }
  std::string Text(int column) const {
    const unsigned char* text = sqlite3_column_text(stmt_, column);
    return text ? std::string(reinterpret_cast<const char*>(text),
                              static_cast<size_t>(sqlite3_column_bytes(stmt_, column)))
                : std::string();
  }

 private:
  void Check(int rc) const {
    if (rc != SQLITE_OK) {
      throw std::runtime_error(std::string("graph db: bind failed: ") + sqlite3_errmsg(db_));
    }
  }
  sqlite3* db_;
  sqlite3_stmt* stmt_ = nullptr;
};

// Rolls back unless committed (an exception between BEGIN and COMMIT writes nothing).
class Transaction {
 public:
  explicit Transaction(sqlite3* db) : db_(db) { Run("BEGIN IMMEDIATE"); }
  ~Transaction() {
    if (!done_) sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
  }
  void Commit() {
    Run("COMMIT");
    done_ = true;
  }

 private:
  void Run(const char* sql) {
    char* error = nullptr;
    if (sqlite3_exec(db_, sql, nullptr, nullptr, &error) != SQLITE_OK) {
      const std::string message = error ? error : "unknown";
      sqlite3_free(error);
      throw std::runtime_error(std::string("graph db: ") + sql + ": " + message);
    }
  }
  sqlite3* db_;
  bool done_ = false;
};

constexpr const char* kSchema = R"sql(
CREATE TABLE IF NOT EXISTS schema_version(version INTEGER NOT NULL);
CREATE TABLE IF NOT EXISTS episodes(
  episode_id TEXT PRIMARY KEY,
  created_unix_ns INTEGER NOT NULL);
CREATE TABLE IF NOT EXISTS steps(
  seq INTEGER PRIMARY KEY AUTOINCREMENT,
  episode_id TEXT NOT NULL REFERENCES episodes(episode_id),
  step INTEGER NOT NULL,
  graph_json TEXT NOT NULL,
  node_count INTEGER NOT NULL,
  edge_count INTEGER NOT NULL,
  written_unix_ns INTEGER NOT NULL,
  UNIQUE(episode_id, step));
)sql";

}  // namespace

// ---- open / close ----------------------------------------------------------------

void GraphDb::Closer::operator()(sqlite3* db) const { sqlite3_close_v2(db); }

GraphDb::GraphDb(const std::string& path, Mode mode, bool fsync_each_step)
    : path_(path), mode_(mode) {
  sqlite3* raw = nullptr;
  const int flags =
      mode == Mode::kReadOnly ? SQLITE_OPEN_READONLY : (SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE);
  const int rc = sqlite3_open_v2(path.c_str(), &raw, flags | SQLITE_OPEN_NOMUTEX, nullptr);
  db_.reset(raw);  // closed on every path below
  if (rc != SQLITE_OK) {
    throw std::runtime_error("graph db: cannot open '" + path +
                             "': " + (raw ? sqlite3_errmsg(raw) : "out of memory"));
  }
  sqlite3_busy_timeout(raw, 5000);
  try {
    if (mode == Mode::kReadWrite) {
      // WAL: readers never block the writer; one fsync-free commit per step by default.
      Exec("PRAGMA journal_mode=WAL");
      Exec(fsync_each_step ? "PRAGMA synchronous=FULL" : "PRAGMA synchronous=NORMAL");
      Exec("PRAGMA foreign_keys=ON");
      Transaction t(raw);
      Exec(kSchema);
      Statement count(raw, "SELECT COUNT(*) FROM schema_version");
      count.Step();
      if (count.Int(0) == 0) {
        Statement insert(raw, "INSERT INTO schema_version(version) VALUES (?)");
        insert.Bind(1, int64_t{kGraphDbSchemaVersion}).Step();
      }
      t.Commit();
    }
    const int version = schema_version();
    if (version != kGraphDbSchemaVersion) {
      throw std::runtime_error("graph db: '" + path + "' has schema version " +
                               std::to_string(version) + ", this build reads " +
                               std::to_string(kGraphDbSchemaVersion));
    }
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(std::string(e.what()) + " (database '" + path + "')");
  }
}

GraphDb::~GraphDb() = default;
GraphDb::GraphDb(GraphDb&&) noexcept = default;
GraphDb& GraphDb::operator=(GraphDb&&) noexcept = default;

void GraphDb::Exec(const char* sql) const {
  char* error = nullptr;
  if (sqlite3_exec(db_.get(), sql, nullptr, nullptr, &error) != SQLITE_OK) {
    const std::string message = error ? error : "unknown";
    sqlite3_free(error);
    throw std::runtime_error("graph db: " + message);
  }
}

int GraphDb::schema_version() const {
  Statement s(db_.get(), "SELECT version FROM schema_version LIMIT 1");
  return s.Step() ? static_cast<int>(s.Int(0)) : 0;
}

// ---- write -----------------------------------------------------------------------

void GraphDb::WriteStep(const graph::SceneGraph& graph, int64_t written_unix_ns) {
  if (mode_ == Mode::kReadOnly) {
    throw std::runtime_error("graph db: '" + path_ + "' is open read-only");
  }
  if (graph.episode_id.empty()) throw std::invalid_argument("graph db: empty episode_id");
  if (graph.step < 0) throw std::invalid_argument("graph db: negative step");
  const std::string json = graph::ToJson(graph);
  sqlite3* db = db_.get();
  Transaction t(db);
  Statement episode(db,
                    "INSERT OR IGNORE INTO episodes(episode_id, created_unix_ns) VALUES (?, ?)");
  episode.Bind(1, graph.episode_id).Bind(2, written_unix_ns).Step();
  // Step 0 starts the episode afresh (its scene was reset): the old steps go with it.
  Statement remove(db, graph.step == 0 ? "DELETE FROM steps WHERE episode_id = ? AND step >= ?"
                                       : "DELETE FROM steps WHERE episode_id = ? AND step = ?");
  remove.Bind(1, graph.episode_id).Bind(2, int64_t{graph.step}).Step();
  Statement insert(db,
                   "INSERT INTO steps(episode_id, step, graph_json, node_count, edge_count, "
                   "written_unix_ns) VALUES (?, ?, ?, ?, ?, ?)");
  insert.Bind(1, graph.episode_id)
      .Bind(2, int64_t{graph.step})
      .Bind(3, json)
      .Bind(4, static_cast<int64_t>(graph.nodes.size()))
      .Bind(5, static_cast<int64_t>(graph.edges.size()))
      .Bind(6, written_unix_ns)
      .Step();
  t.Commit();
}

// ---- read ------------------------------------------------------------------------

std::vector<EpisodeSummary> GraphDb::ListEpisodes() const {
  // One statement: one consistent snapshot, even while a writer commits.
  Statement s(db_.get(),
              "SELECT e.episode_id, COUNT(s.step), MIN(s.step), MAX(s.step), "
              "(SELECT node_count FROM steps l WHERE l.episode_id = e.episode_id "
              " ORDER BY l.step DESC LIMIT 1), MAX(s.written_unix_ns) "
              "FROM episodes e JOIN steps s ON s.episode_id = e.episode_id "
              "GROUP BY e.episode_id ORDER BY MIN(s.seq)");
  std::vector<EpisodeSummary> out;
  while (s.Step()) {
    EpisodeSummary e;
    e.episode_id = s.Text(0);
    e.steps = static_cast<int>(s.Int(1));
    e.first_step = static_cast<int>(s.Int(2));
    e.last_step = static_cast<int>(s.Int(3));
    e.node_count = static_cast<int>(s.Int(4));
    e.last_written_unix_ns = s.Int(5);
    out.push_back(std::move(e));
  }
  return out;
}

std::vector<StepSummary> GraphDb::ListSteps(const std::string& episode_id) const {
  Statement s(db_.get(),
              "SELECT step, node_count, edge_count, written_unix_ns FROM steps "
              "WHERE episode_id = ? ORDER BY step");
  s.Bind(1, episode_id);
  std::vector<StepSummary> out;
  while (s.Step()) {
    out.push_back(StepSummary{static_cast<int>(s.Int(0)), static_cast<int>(s.Int(1)),
                              static_cast<int>(s.Int(2)), s.Int(3)});
  }
  return out;
}

std::optional<graph::SceneGraph> GraphDb::LoadStep(const std::string& episode_id, int step) const {
  Statement s(db_.get(), "SELECT graph_json FROM steps WHERE episode_id = ? AND step = ?");
  s.Bind(1, episode_id).Bind(2, int64_t{step});
  if (!s.Step()) return std::nullopt;
  return graph::SceneGraphFromJson(s.Text(0));
}

std::optional<graph::SceneGraph> GraphDb::LoadLatest(const std::string& episode_id) const {
  Statement s(db_.get(),
              "SELECT graph_json FROM steps WHERE episode_id = ? ORDER BY step DESC LIMIT 1");
  s.Bind(1, episode_id);
  if (!s.Step()) return std::nullopt;
  return graph::SceneGraphFromJson(s.Text(0));
}

std::optional<graph::SceneGraph> GraphDb::LoadLatest() const {
  Statement s(db_.get(), "SELECT graph_json FROM steps ORDER BY seq DESC LIMIT 1");
  if (!s.Step()) return std::nullopt;
  return graph::SceneGraphFromJson(s.Text(0));
}

}  // namespace mqa::graph_store
