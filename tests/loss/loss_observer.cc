// The frame side of tests/loss/loss_test.sh: subscribes to the settled frames
// (rt/mqa/observation, latest state) and the colour stream
// (rt/camera/color/image_raw, best effort) and prints one line per sample,
//   <unix time s> observation <episode> <step> <bytes>
//   <unix time s> image <stamp s> <bytes>
// flushed at once, until SIGINT/SIGTERM. Domain, transport and security come
// from the environment like every mqa process.

#include <chrono>
#include <cstdio>
#include <mutex>

#include "components/common/dds/subscriber.h"
#include "components/common/node/signals.h"
#include "mqa/msg/ObservationPubSubTypes.h"
#include "sensor_msgs/msg/ImagePubSubTypes.h"

namespace {

double Now() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

std::mutex g_out;

}  // namespace

int main() {
  mqa::BlockTerminationSignals();
  mqa::dds::Participant p(mqa::dds::ParticipantOptions::Named("loss-observer"));
  mqa::dds::Subscriber<mqa::msg::ObservationPubSubType> observations(
      p, mqa::dds::topics::kObservation,
      [](const mqa::msg::Observation& o, const mqa::dds::ReceiveInfo&) {
        std::lock_guard<std::mutex> lock(g_out);
        std::printf("%.6f observation %s %u %zu\n", Now(), o.episode_id().c_str(), o.step(),
                    o.color().data().size() + o.depth().data().size());
        std::fflush(stdout);
      });
  mqa::dds::Subscriber<sensor_msgs::msg::ImagePubSubType> images(
      p, mqa::dds::topics::kColorImage,
      [](const sensor_msgs::msg::Image& m, const mqa::dds::ReceiveInfo&) {
        std::lock_guard<std::mutex> lock(g_out);
        std::printf("%.6f image %d.%09u %zu\n", Now(), m.header().stamp().sec(),
                    m.header().stamp().nanosec(), m.data().size());
        std::fflush(stdout);
      });
  std::fprintf(stderr, "loss_observer: ready\n");
  mqa::WaitForTerminationSignal();
  return 0;
}
