#include "components/cli/episode_command.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <optional>
#include <stdexcept>

#include "components/cli/cli_args.h"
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

int64_t ParseIntArg(const std::string& text, const char* name) {
  size_t used = 0;
  int64_t v = 0;
  try {
    v = std::stoll(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size()) {
    throw std::invalid_argument(std::string(name) + ": expected an integer, got '" + text + "'");
  }
  // The wire field is int32: a larger value would wrap into another cell.
  if (v < INT32_MIN || v > INT32_MAX) {
    throw std::invalid_argument(std::string(name) + ": " + text + " is out of range");
  }
  return v;
}
}  // namespace

int RunResetCommand(const std::vector<std::string>& raw) {
  const CliArgs args(raw, {"--seed", "--difficulty", "--episode", "--timeout"}, {});
  if (!args.positional().empty()) {
    throw std::invalid_argument("unexpected argument '" + args.positional()[0] + "'");
  }
  const std::string difficulty = args.Get("--difficulty", "easy");
  if (difficulty != "easy" && difficulty != "hard") {
    throw std::invalid_argument("--difficulty: expected easy or hard, got '" + difficulty + "'");
  }
  const double timeout_s = args.GetDouble("--timeout", 120.0, 0.0, 86400.0);
  mqa::msg::EpisodeControl control;
  control.episode_id(args.Get("--episode", "ep-" + std::to_string(getpid())));
  control.command(mqa::msg::EPISODE_RESET);
  control.seed(static_cast<uint64_t>(args.GetInt("--seed", 1, 0, INT64_MAX)));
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
  const CliArgs args(raw, {"--episode", "--step", "--timeout"}, {"--stop"});
  mqa::msg::PushAction action;
  action.action_id(MakeActionId());
  action.episode_id(args.Get("--episode", ""));
  action.step(static_cast<uint32_t>(args.GetInt("--step", 1, 0, 1000000)));
  if (args.Has("--stop")) {
    if (!args.positional().empty()) {
      throw std::invalid_argument("--stop takes no cell or direction (got '" +
                                  args.positional()[0] + "')");
    }
    action.stop(true);
  } else {
    if (args.positional().size() != 3) {
      throw std::invalid_argument(
          "usage: mqa push GX GY DIR (grid 0..27, direction 0..7) | --stop");
    }
    // Range checks are the driver's job: it answers with a reason.
    action.grid_x(static_cast<int32_t>(ParseIntArg(args.positional()[0], "GX")));
    action.grid_y(static_cast<int32_t>(ParseIntArg(args.positional()[1], "GY")));
    action.direction(static_cast<int32_t>(ParseIntArg(args.positional()[2], "DIR")));
  }
  const double timeout_s = args.GetDouble("--timeout", 120.0, 0.0, 86400.0);

  Mailbox<mqa::msg::ActionResult> mailbox;
  dds::Participant participant(dds::ParticipantOptions::Named("mqa-push"));
  dds::Subscriber<mqa::msg::ActionResultPubSubType> sub(
      participant, dds::topics::kActionResult,
      [&](const mqa::msg::ActionResult& r, const dds::ReceiveInfo&) {
        if (r.action_id() == action.action_id()) mailbox.Put(r);
      });
  dds::Publisher<mqa::msg::PushActionPubSubType> pub(participant, dds::topics::kPushAction);
  // Discovery both ways before the push: the driver's push reader (it gets the push) and its
  // result writer (the result is volatile: written before our reader matched, it would be
  // lost and the caller told nothing). Many callers starting at once make discovery slow, so
  // wait on the matches, within the same --timeout as the answer.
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
  if (!sub.WaitForPublishers(1, left_s())) {
    std::fprintf(stderr, "mqa push: no robot driver publishes %s within %.1f s\n",
                 std::string(dds::topics::kActionResult).c_str(), timeout_s);
    return 3;
  }
  pub.Publish(action);
  const std::optional<mqa::msg::ActionResult> result = mailbox.WaitFor(timeout_s);
  if (!result) {
    std::fprintf(stderr, "mqa push: no result within %.1f s\n", timeout_s);
    return 3;
  }
  std::printf("%s\n", Format(*result).c_str());
  return result->accepted() ? 0 : 1;
}

}  // namespace mqa::cli
