#include "components/cli/episode_command.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <optional>
#include <stdexcept>

#include "components/cli/cli11_parse.h"
#include "components/cli/mailbox.h"
#include "components/cli/wire_format.h"
#include "components/common/dds/publisher.h"
#include "components/common/dds/subscriber.h"
#include "mqa/msg/ActionResultPubSubTypes.h"
#include "mqa/msg/EpisodeControlPubSubTypes.h"
#include "mqa/msg/PushActionPubSubTypes.h"
#include "mqa/msg/SimStatusPubSubTypes.h"

namespace mqa::cli {

namespace {
// Unique per process and call; nothing depends on its value.
uint64_t MakeActionId() {
  const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(
                      std::chrono::system_clock::now().time_since_epoch())
                      .count();
  return (static_cast<uint64_t>(getpid()) << 40) ^ static_cast<uint64_t>(ns);
}

}  // namespace

int RunResetCommand(const std::vector<std::string>& raw) {
  CLI::App app{"mqa reset: a new scene in the simulation (waits for it to settle)", "mqa reset"};
  uint64_t seed = 1;
  std::string difficulty = "easy", episode = "ep-" + std::to_string(getpid());
  double timeout_s = 120.0;
  app.add_option("--seed", seed, "scene seed")->check(CLI::Range(uint64_t{0}, uint64_t{INT64_MAX}));
  app.add_option("--difficulty", difficulty, "easy | hard")->check(CLI::IsMember({"easy", "hard"}));
  app.add_option("--episode", episode, "episode id (default ep-<pid>)");
  app.add_option("--timeout", timeout_s, "seconds to wait for the sim")
      ->check(CLI::Range(0.0, 86400.0));
  if (const auto rc = ParseCommandLine(app, raw)) return *rc;
  mqa::msg::EpisodeControl control;
  control.episode_id(episode);
  control.command(mqa::msg::EPISODE_RESET);
  control.seed(seed);
  control.difficulty(difficulty == "hard" ? mqa::msg::DIFFICULTY_HARD : mqa::msg::DIFFICULTY_EASY);

  Mailbox<mqa::msg::SimStatus> mailbox;
  dds::Participant participant(dds::ParticipantOptions::Named("mqa-reset"));
  dds::Subscriber<mqa::msg::SimStatusPubSubType> sub(
      participant, dds::topics::kSimStatus,
      [&](const mqa::msg::SimStatus& s, const dds::ReceiveInfo&) {
        if (s.episode_id() != control.episode_id()) return;
        if (s.state() == mqa::msg::SIM_SETTLED || s.state() == mqa::msg::SIM_ERROR) mailbox.Put(s);
      });
  dds::Publisher<mqa::msg::EpisodeControlPubSubType> pub(participant, dds::topics::kEpisodeControl);
  if (!pub.WaitForSubscribers(1, timeout_s)) {
    std::fprintf(stderr, "mqa reset: no simulation subscribes to %s within %.1f s\n",
                 std::string(dds::topics::kEpisodeControl).c_str(), timeout_s);
    return 3;
  }
  pub.Publish(control);
  const std::optional<mqa::msg::SimStatus> done = mailbox.WaitFor(timeout_s);
  if (!done) {
    std::fprintf(stderr, "mqa reset: the simulation did not settle within %.1f s\n", timeout_s);
    return 3;
  }
  std::printf("%s\n", Format(*done).c_str());
  return done->state() == mqa::msg::SIM_SETTLED ? 0 : 1;
}

int RunDdsPushCommand(const std::vector<std::string>& raw) {
  CLI::App app{"mqa push: one push through the robot driver (waits for its result)", "mqa push"};
  int64_t gx = 0, gy = 0, dir = 0;
  bool stop = false;
  std::string episode;
  uint32_t step = 1;
  double timeout_s = 120.0;
  // The push grid is 28 x 28 cells, directions 0..7 (CONTRIBUTING.md): a value outside them
  // (4294967306 included, which the int32 wire field would wrap to cell 10) is a usage error.
  CLI::Option* gx_opt = app.add_option("GX", gx, "grid column 0..27")->check(CLI::Range(0, 27));
  app.add_option("GY", gy, "grid row 0..27")->check(CLI::Range(0, 27));
  CLI::Option* dir_opt = app.add_option("DIR", dir, "direction 0..7 (0 = +u of the image, 2 = +v)")
                             ->check(CLI::Range(0, 7));
  app.add_flag("--stop", stop, "ask the driver to stop (takes no cell)");
  app.add_option("--episode", episode, "the episode the push belongs to");
  app.add_option("--step", step, "the step the push follows")->check(CLI::Range(0, 1000000));
  app.add_option("--timeout", timeout_s, "seconds to wait for the driver and the result")
      ->check(CLI::Range(0.0, 86400.0));
  if (const auto rc = ParseCommandLine(app, raw)) return *rc;
  if (stop && gx_opt->count() > 0) {
    std::fprintf(stderr, "mqa push: --stop takes no cell or direction (got '%lld')\n",
                 static_cast<long long>(gx));
    return 2;
  }
  if (!stop && dir_opt->count() == 0) {  // GX and GY come before DIR
    std::fprintf(stderr,
                 "mqa push: expected GX GY DIR (grid 0..27, direction 0..7) or --stop\n"
                 "Run with --help for more information.\n");
    return 2;
  }
  mqa::msg::PushAction action;
  action.action_id(MakeActionId());
  action.episode_id(episode);
  action.step(step);
  action.stop(stop);
  if (!stop) {
    action.grid_x(static_cast<int32_t>(gx));
    action.grid_y(static_cast<int32_t>(gy));
    action.direction(static_cast<int32_t>(dir));
  }

  Mailbox<mqa::msg::ActionResult> mailbox;
  dds::Participant participant(dds::ParticipantOptions::Named("mqa-push"));
  dds::Subscriber<mqa::msg::ActionResultPubSubType> sub(
      participant, dds::topics::kActionResult,
      [&](const mqa::msg::ActionResult& r, const dds::ReceiveInfo&) {
        if (r.action_id() == action.action_id()) mailbox.Put(r);
      });
  dds::Publisher<mqa::msg::PushActionPubSubType> pub(participant, dds::topics::kPushAction);
  // The driver's push reader must have matched (the push is volatile). The result needs no
  // wait: results are kept (result profile, transient local), so a result the driver writes
  // before it has discovered our reader still reaches us when it does. Many callers starting
  // at once make discovery slow, so the match and the answer share the one --timeout.
  const auto start = std::chrono::steady_clock::now();
  const auto left_s = [&] {
    const double spent =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return std::max(0.0, timeout_s - spent);
  };
  if (!pub.WaitForSubscribers(1, left_s())) {
    std::fprintf(stderr, "mqa push: no robot driver subscribes to %s within %.1f s\n",
                 std::string(dds::topics::kPushAction).c_str(), timeout_s);
    return 3;
  }
  pub.Publish(action);
  const std::optional<mqa::msg::ActionResult> result = mailbox.WaitFor(left_s());
  if (!result) {
    std::fprintf(stderr, "mqa push: no result within %.1f s\n", timeout_s);
    return 3;
  }
  std::printf("%s\n", Format(*result).c_str());
  return result->accepted() ? 0 : 1;
}

}  // namespace mqa::cli
