// An optimised build (this file is compiled with -O2 like the rest, and with
// -DNDEBUG removed by mqa::simbody) runs a small Simbody system: a pendulum
// swings with the period of small oscillations. If NDEBUG leaked into a Simbody
// client, realizeTopology() would crash here.

#include <gtest/gtest.h>

#include <Simbody.h>
#include <cmath>

namespace {

TEST(SimbodyNdebugTest, PendulumSwingsWithTheExpectedPeriod) {
#ifdef NDEBUG
  FAIL() << "NDEBUG is defined in a Simbody client; see cmake/MqaDependencies.cmake";
#endif
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter(system);
  SimTK::GeneralForceSubsystem forces(system);
  SimTK::Force::Gravity gravity(forces, matter, -SimTK::YAxis, 9.81);
  const double length_m = 0.5;
  SimTK::Body::Rigid body(SimTK::MassProperties(1.0, SimTK::Vec3(0), SimTK::Inertia(1e-6)));
  SimTK::MobilizedBody::Pin pendulum(matter.Ground(), SimTK::Transform(), body,
                                     SimTK::Transform(SimTK::Vec3(0, length_m, 0)));
  SimTK::State state = system.realizeTopology();
  pendulum.setOneQ(state, 0, 0.05);  // small angle (rad)
  SimTK::RungeKuttaMersonIntegrator integrator(system);
  integrator.setAccuracy(1e-8);
  SimTK::TimeStepper stepper(system, integrator);
  stepper.initialize(state);
  // After one full small-angle period the pendulum is back where it started.
  const double period_s = 2 * SimTK::Pi * std::sqrt(length_m / 9.81);
  stepper.stepTo(period_s);
  EXPECT_NEAR(pendulum.getOneQ(stepper.getState(), 0), 0.05, 1e-3);
  stepper.stepTo(1.5 * period_s);
  EXPECT_NEAR(pendulum.getOneQ(stepper.getState(), 0), -0.05, 1e-3);
}

}  // namespace
