#include "components/common/node/health.h"

#include <gtest/gtest.h>

namespace mqa {
namespace {

TEST(HealthTest, CountsAndState) {
  HealthMonitor h("sim");
  h.CountIn();
  h.CountIn();
  h.CountOut();
  h.CountError("bad frame");
  h.SetState(HealthState::kDegraded, "slow");
  const HealthReport r = h.CalcReport();
  EXPECT_EQ(r.component, "sim");
  EXPECT_EQ(r.messages_in, 2u);
  EXPECT_EQ(r.messages_out, 1u);
  EXPECT_EQ(r.errors, 1u);
  EXPECT_EQ(r.state, HealthState::kDegraded);
  EXPECT_EQ(r.message, "slow");
  EXPECT_GT(r.pid, 0);
  EXPECT_EQ(HealthStateName(HealthState::kOk), "OK");
}

}  // namespace
}  // namespace mqa
