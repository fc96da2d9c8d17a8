#pragma once
// mqa bench episode: question to answer over DDS, every component in its own process.
//
//   mqa bench episode [--launch deploy/launch/local.yaml] [--difficulty easy|hard ...]
//                     [--scenes N] [--seed S] [--question TEXT ...] [--max-steps K]
//                     [--json FILE]
//
// With --launch it starts the components of that launch file itself (`mqa launch FILE` as a
// child process, on the file's domain) and stops them at the end; without it, it measures the
// system already running on this domain. Per difficulty, scene i (seed S + i) and question j:
// a reset (its own episode id), a wait for the scene graph of step 0 (the system is ready), the
// question, and the wall time until its Answer. Printed per difficulty: the median and p90 of
// question -> answer against the targets (hard median <= 5 s, p90 <= 8 s; easy median
// <= 2 s), the reset and ready times, and where the time went (bench_timeline.h: the gap before
// each message the system wrote for the episode, charged to the stage that wrote it), as the
// median seconds per question of each stage. Exit 0 when every question was answered, 1 when
// some were not (or answered ERROR), 2 on bad usage, 3 when no system answers at all.

#include <string>
#include <vector>

namespace mqa::cli {

int RunBenchEpisodeCommand(const std::vector<std::string>& args);

}  // namespace mqa::cli
