// Reference log for pp-cli's `--format ompl-log` (issue 19): OMPL's own ompl::tools::Benchmark
// (Debian's libompl-dev, OMPL 1.5.2) runs RRT, RRTConnect and RRTstar on a small 2D problem and
// writes its benchmark log with saveResultsToFile. pp-cli's tests read the log it wrote
// (crates/pp-cli/tests/data/ompl/reference.log) to check that pp's writer and reader follow the
// format OMPL itself writes, and that ompl_benchmark_statistics loads both alike.
//
// The problem: the square [0, 10]², a wall [4, 6] × [0, 8] (a gap above it), start (1, 1), goal
// (9, 1), a point robot; motions are checked by OMPL's discrete motion validator. A fourth
// configuration, RRTConnect with a range of 1e-4 named "RRTConnect_tiny_range", cannot reach the
// goal within the time limit and gives no solution path (RRTConnect reports no approximate
// solutions), so the reference holds runs whose solution properties are missing.
//
// Build and run: crates/pp-cli/benches/ompl/reference_log.sh (it uses this file only).
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/rrt/RRT.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/tools/benchmark/Benchmark.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>

namespace ob = ompl::base;
namespace og = ompl::geometric;

int main(int argc, char **argv) {
  if (argc != 5) {
    std::fprintf(stderr, "usage: %s OUT.log RUNS TIME_LIMIT_S SEED\n", argv[0]);
    return 2;
  }
  const std::string out = argv[1];
  const unsigned runs = static_cast<unsigned>(std::strtoul(argv[2], nullptr, 10));
  const double time_limit = std::strtod(argv[3], nullptr);
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  ompl::RNG::setSeed(std::strtoul(argv[4], nullptr, 10));

  auto space = std::make_shared<ob::RealVectorStateSpace>(2);
  ob::RealVectorBounds bounds(2);
  bounds.setLow(0.0);
  bounds.setHigh(10.0);
  space->setBounds(bounds);

  og::SimpleSetup ss(space);
  ss.setStateValidityChecker([](const ob::State *state) {
    const auto *xy = state->as<ob::RealVectorStateSpace::StateType>()->values;
    const bool in_wall = xy[0] >= 4.0 && xy[0] <= 6.0 && xy[1] >= 0.0 && xy[1] <= 8.0;
    return !in_wall;
  });
  ob::ScopedState<> start(space), goal(space);
  start[0] = 1.0;
  start[1] = 1.0;
  goal[0] = 9.0;
  goal[1] = 1.0;
  ss.setStartAndGoalStates(start, goal);

  ompl::tools::Benchmark benchmark(ss, "wall_with_gap_2d");
  benchmark.addExperimentParameter("world_size", "REAL", "10");
  const auto si = ss.getSpaceInformation();
  benchmark.addPlanner(std::make_shared<og::RRT>(si));
  benchmark.addPlanner(std::make_shared<og::RRTConnect>(si));
  benchmark.addPlanner(std::make_shared<og::RRTstar>(si));
  auto tiny = std::make_shared<og::RRTConnect>(si);
  tiny->setName("RRTConnect_tiny_range");
  tiny->setRange(1e-4);
  benchmark.addPlanner(tiny);

  ompl::tools::Benchmark::Request request(time_limit, 1024.0, runs);
  request.displayProgress = false;
  request.saveConsoleOutput = false;
  request.timeBetweenUpdates = time_limit / 4.0;
  benchmark.benchmark(request);
  return benchmark.saveResultsToFile(out.c_str()) ? 0 : 1;
}
