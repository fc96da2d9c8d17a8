#include "components/ur_driver/core/ur_driver_core.h"

#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cmath>
#include <regex>
#include <thread>

#include "components/ur_driver/core/tcp_client.h"

namespace mqa::ur_driver {
namespace {

sim::DepthImage Floor() { return sim::DepthImage(224, 224, 1.0f); }

// A one-shot TCP listener on 127.0.0.1:<ephemeral> that reads until the peer closes.
class Listener {
 public:
  Listener() {
    fd_ = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    a.sin_port = 0;
    EXPECT_EQ(::bind(fd_, reinterpret_cast<sockaddr*>(&a), sizeof(a)), 0);
    EXPECT_EQ(::listen(fd_, 1), 0);
    socklen_t len = sizeof(a);
    ::getsockname(fd_, reinterpret_cast<sockaddr*>(&a), &len);
    port_ = ntohs(a.sin_port);
    thread_ = std::thread([this] {
      const int c = ::accept(fd_, nullptr, nullptr);
      if (c < 0) return;
      char buf[4096];
      for (ssize_t n; (n = ::read(c, buf, sizeof(buf))) > 0;) received_.append(buf, n);
      ::close(c);
    });
  }
  ~Listener() {
    if (thread_.joinable()) {
      ::shutdown(fd_, SHUT_RDWR);
      thread_.join();
    }
    ::close(fd_);
  }
  int port() const { return port_; }
  std::string Wait() {
    thread_.join();
    return received_;
  }

 private:
  int fd_ = -1;
  int port_ = 0;
  std::thread thread_;
  std::string received_;
};

UrDriverOptions UrScriptOptions(int port, double* clock) {
  UrDriverOptions o;
  o.backend = Backend::kUrScript;
  o.robot_host = "127.0.0.1";
  o.robot_port = port;
  o.connect_timeout_ms = 1000;
  o.send_timeout_ms = 1000;
  o.clock = [clock] { return *clock; };
  return o;
}

TEST(UrDriverCoreTest, UrScriptBackendSendsAProgram) {
  Listener robot;
  double now = 100.0;
  UrDriverCore core(robot::MakeDefaultPushPlanner(), UrScriptOptions(robot.port(), &now));
  const PushActionCore action{"ep1", 3, 77, 14, 10, 0, false};
  const DriverResponse r = core.Handle(action, Floor());
  ASSERT_TRUE(r.result.accepted) << r.result.reason;
  EXPECT_TRUE(r.final);
  EXPECT_EQ(r.result.action_id, 77u);
  EXPECT_EQ(r.result.episode_id, "ep1");
  const std::string script = robot.Wait();
  EXPECT_EQ(script, r.urscript);
  EXPECT_EQ(script.rfind("def mqa_push():", 0), 0u);
  EXPECT_NE(script.find("\nend\n"), std::string::npos);
  // Every joint target is finite and inside the UR limits.
  const std::regex move(R"((movej|movel)\(\[([^\]]*)\], a=([0-9.e+-]+), v=([0-9.e+-]+))");
  int moves = 0;
  for (auto it = std::sregex_iterator(script.begin(), script.end(), move);
       it != std::sregex_iterator(); ++it) {
    ++moves;
    std::stringstream joints((*it)[2].str());
    std::string tok;
    int n = 0;
    while (std::getline(joints, tok, ',')) {
      const double q = std::stod(tok);
      EXPECT_TRUE(std::isfinite(q));
      EXPECT_LE(std::abs(q), 2 * M_PI);
      ++n;
    }
    EXPECT_EQ(n, 6);
    EXPECT_GT(std::stod((*it)[3].str()), 0.0);
    EXPECT_GT(std::stod((*it)[4].str()), 0.0);
  }
  EXPECT_EQ(moves, 6);

  // Busy while the program runs (by the injected clock), free afterwards.
  EXPECT_TRUE(core.busy());
  const DriverResponse busy = core.Handle({"ep1", 4, 78, 14, 10, 0, false}, Floor());
  EXPECT_FALSE(busy.result.accepted);
  EXPECT_EQ(busy.result.reject_code, static_cast<uint8_t>(robot::RejectCode::kBusy));
  // A stop is acknowledged even while busy, without motion.
  const DriverResponse stop = core.Handle({"ep1", 4, 79, 0, 0, 0, true}, Floor());
  EXPECT_TRUE(stop.result.accepted);
  EXPECT_TRUE(stop.urscript.empty());
  now += r.plan.joint_trajectory.duration_s() + 0.01;
  EXPECT_FALSE(core.busy());
}

TEST(UrDriverCoreTest, UnreachableRobotIsReportedNotCrashed) {
  int port = 0;
  {
    Listener closed;  // bound then closed: nothing listens there afterwards
    port = closed.port();
  }
  double now = 0.0;
  UrDriverCore core(robot::MakeDefaultPushPlanner(), UrScriptOptions(port, &now));
  const DriverResponse r = core.Handle({"ep", 0, 1, 14, 14, 0, false}, Floor());
  EXPECT_FALSE(r.result.accepted);
  EXPECT_EQ(r.result.reject_code, static_cast<uint8_t>(robot::RejectCode::kExecutionFailed));
  EXPECT_NE(r.result.reason.find("sending URScript failed"), std::string::npos);
  EXPECT_FALSE(core.busy());
  EXPECT_FALSE(TcpSendAll("no.such.host.invalid", 30002, "x", 200, 200).ok);
  EXPECT_FALSE(TcpSendAll("127.0.0.1", 70000, "x", 200, 200).ok);
}

TEST(UrDriverCoreTest, SimBackendProducesATrajectoryAndWaitsForTheSim) {
  UrDriverOptions o;
  double now = 0;
  o.clock = [&now] { return now; };
  UrDriverCore core(robot::MakeDefaultPushPlanner(), o);
  const DriverResponse r = core.Handle({"ep", 2, 5, 12, 12, 6, false}, Floor());
  ASSERT_TRUE(r.result.accepted) << r.result.reason;
  EXPECT_FALSE(r.final);
  ASSERT_TRUE(r.trajectory.has_value());
  EXPECT_EQ(r.trajectory->action_id, 5u);
  EXPECT_EQ(r.trajectory->step, 2u);
  EXPECT_EQ(r.trajectory->joint_names.size(), 6u);
  EXPECT_EQ(r.trajectory->Validate(), "");
  EXPECT_TRUE(core.busy());
  EXPECT_EQ(core.Handle({"ep", 3, 6, 12, 12, 6, false}, Floor()).result.reject_code,
            static_cast<uint8_t>(robot::RejectCode::kBusy));
  const ActionResultCore wrong = core.OnTrajectoryDone(99, true, {});
  EXPECT_FALSE(wrong.accepted);
  const ActionResultCore done = core.OnTrajectoryDone(5, true, {3, 4});
  EXPECT_TRUE(done.accepted);
  EXPECT_EQ(done.objects_moved, (std::vector<int32_t>{3, 4}));
  EXPECT_EQ(done.step, 2u);
  EXPECT_FALSE(core.busy());
  // A failed execution is reported.
  ASSERT_TRUE(core.Handle({"ep", 4, 7, 12, 12, 0, false}, Floor()).result.accepted);
  const ActionResultCore failed = core.OnTrajectoryDone(7, false, {}, "sim diverged");
  EXPECT_EQ(failed.reject_code, static_cast<uint8_t>(robot::RejectCode::kExecutionFailed));
  EXPECT_EQ(failed.reason, "sim diverged");
}

TEST(UrDriverCoreTest, RejectsBadActionsWithReasons) {
  UrDriverCore core(robot::MakeDefaultPushPlanner(), UrDriverOptions{});
  struct Case {
    PushActionCore a;
    robot::RejectCode code;
  };
  const Case cases[] = {{{"e", 0, 1, 28, 0, 0, false}, robot::RejectCode::kOutOfGrid},
                        {{"e", 0, 2, 5, -1, 0, false}, robot::RejectCode::kOutOfGrid},
                        {{"e", 0, 3, 5, 5, 11, false}, robot::RejectCode::kInvalid},
                        {{"e", 0, 4, 0, 14, 0, false}, robot::RejectCode::kOutOfBin}};
  for (const Case& c : cases) {
    const DriverResponse r = core.Handle(c.a, Floor());
    EXPECT_FALSE(r.result.accepted);
    EXPECT_TRUE(r.final);
    EXPECT_EQ(r.result.reject_code, static_cast<uint8_t>(c.code)) << r.result.reason;
    EXPECT_FALSE(r.result.reason.empty());
    EXPECT_EQ(r.result.action_id, c.a.action_id);
  }
  sim::DepthImage nan_depth(224, 224, std::nanf(""));
  EXPECT_EQ(core.Handle({"e", 0, 5, 14, 14, 0, false}, nan_depth).result.reject_code,
            static_cast<uint8_t>(robot::RejectCode::kInvalid));
  EXPECT_FALSE(core.busy());
  EXPECT_THROW(ParseBackend("ros"), std::invalid_argument);
  EXPECT_EQ(ParseBackend("urscript"), Backend::kUrScript);
}

TEST(UrDriverCoreTest, UnreachablePointsAreRejectedWithReasons) {
  // The same arm 0.85 m behind the bin centre cannot reach the far side.
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
  X_WB.translation() = Eigen::Vector3d(0, -0.85, 0);
  robot::PushPlannerOptions po;
  po.p_WT_home = Eigen::Vector3d(0, -0.68, 0.45);
  UrDriverCore core(
      robot::PushPlanner(
          robot::Kinematics(robot::ArmModel::FromUrdfFile(robot::DefaultUr5UrdfPath()), X_WB),
          sim::CameraModel::DefaultTopDown(), po),
      UrDriverOptions{});
  const DriverResponse r = core.Handle({"e", 0, 9, 14, 3, 6, false}, Floor());
  EXPECT_FALSE(r.result.accepted);
  EXPECT_EQ(r.result.reject_code, static_cast<uint8_t>(robot::RejectCode::kUnreachable));
  EXPECT_NE(r.result.reason.find("not reached"), std::string::npos) << r.result.reason;
  EXPECT_FALSE(r.trajectory.has_value());
  EXPECT_FALSE(core.busy());
}

}  // namespace
}  // namespace mqa::ur_driver
