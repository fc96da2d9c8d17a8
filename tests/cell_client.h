#pragma once
// A planner stand-in on the robot cell's topics, for the system tests: it records every
// sim status, ground truth, observation and action result it receives, publishes episode
// control and pushes, and resets a scene waiting on the settled status (never a sleep).

#include <optional>
#include <string>

#include "components/common/dds/publisher.h"
#include "components/common/dds/subscriber.h"
#include "mqa/msg/ActionResultPubSubTypes.h"
#include "mqa/msg/EpisodeControlPubSubTypes.h"
#include "mqa/msg/GroundTruthPubSubTypes.h"
#include "mqa/msg/ObservationPubSubTypes.h"
#include "mqa/msg/PushActionPubSubTypes.h"
#include "mqa/msg/SimStatusPubSubTypes.h"
#include "tests/system_test_helpers.h"

namespace mqa::systest {

class CellClient {
 public:
  explicit CellClient(const std::string& name)
      : participant(dds::ParticipantOptions::Named(name)),
        control(participant, dds::topics::kEpisodeControl),
        push(participant, dds::topics::kPushAction),
        status_sub_(
            participant, dds::topics::kSimStatus,
            [this](const mqa::msg::SimStatus& s, const dds::ReceiveInfo&) { statuses.Set(s); }),
        truth_sub_(
            participant, dds::topics::kGroundTruthObjects,
            [this](const mqa::msg::GroundTruth& g, const dds::ReceiveInfo&) { truths.Set(g); }),
        observation_sub_(participant, dds::topics::kObservation,
                         [this](const mqa::msg::Observation& o, const dds::ReceiveInfo&) {
                           observations.Set(o);
                         }),
        result_sub_(
            participant, dds::topics::kActionResult,
            [this](const mqa::msg::ActionResult& r, const dds::ReceiveInfo&) { results.Set(r); }) {}

  // Resets `episode` and waits for its settled status, then returns the truth of its first
  // frame (nullopt when either does not come within timeout_s).
  std::optional<mqa::msg::GroundTruth> Reset(const std::string& episode, uint64_t seed,
                                             uint8_t difficulty, double timeout_s = 120) {
    mqa::msg::EpisodeControl reset;
    reset.episode_id(episode);
    reset.command(mqa::msg::EPISODE_RESET);
    reset.seed(seed);
    reset.difficulty(difficulty);
    control.Publish(reset);
    if (!statuses.WaitFor(
            [&](const mqa::msg::SimStatus& s) {
              return s.episode_id() == episode && s.state() == mqa::msg::SIM_SETTLED;
            },
            timeout_s)) {
      return std::nullopt;
    }
    return truths.WaitFor(
        [&](const mqa::msg::GroundTruth& g) { return g.episode_id() == episode && g.step() == 0; },
        30);
  }

  // Waits until the driver's ActionResult writer matched (results are volatile).
  bool WaitForResultWriter(double timeout_s) const {
    return result_sub_.WaitForPublishers(1, timeout_s);
  }

  // Declared first: the endpoints below live on it.
  dds::Participant participant;
  Latest<mqa::msg::SimStatus> statuses;
  Latest<mqa::msg::GroundTruth> truths;
  Latest<mqa::msg::Observation> observations;
  Latest<mqa::msg::ActionResult> results;
  dds::Publisher<mqa::msg::EpisodeControlPubSubType> control;
  dds::Publisher<mqa::msg::PushActionPubSubType> push;

 private:
  dds::Subscriber<mqa::msg::SimStatusPubSubType> status_sub_;
  dds::Subscriber<mqa::msg::GroundTruthPubSubType> truth_sub_;
  dds::Subscriber<mqa::msg::ObservationPubSubType> observation_sub_;
  dds::Subscriber<mqa::msg::ActionResultPubSubType> result_sub_;
};

}  // namespace mqa::systest
