#pragma once
// Where the time of one question goes, from the messages the system wrote while answering it
// (`mqa bench episode`). Every message of the episode written between the question and its
// answer is an event (its writer's source timestamp); the gap before each event is charged to
// the stage that wrote it: a gap ending at a Detections is perception, at a SceneGraph the
// graph store, at a PushAction or an ExplorationStatus the planner, at a JointTrajectory or an
// ActionResult the driver (push planning and IK; the result once the sim reported the motion
// done), at an Observation the simulator (the push played on the arm, the settle and the
// render), at an ExplorationRequest or the Answer the QA service.
// Every hop's DDS latency is inside the gap of the message it delivers. On one host the clocks
// agree; across hosts the split is only as good as their synchronisation.

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace mqa::cli {

struct TimelineEvent {
  int64_t t_ns = 0;   // writer's source timestamp
  std::string stage;  // e.g. "perception"
};

// Seconds per stage between start_ns (the question written) and the last event; events before
// start_ns are ignored, the others are taken in time order. Stages with no event are absent.
std::map<std::string, double> AttributeGaps(int64_t start_ns, std::vector<TimelineEvent> events);

// The stage a message of `topic` (dds::topics, e.g. "rt/mqa/detections") is charged to, or ""
// for a topic that is not part of an answer's critical path.
std::string StageOfTopic(const std::string& topic);

}  // namespace mqa::cli
