// OMPL peer for pp-sampling's benches/planners.rs: the same 2D fixtures (read from the file the
// Rust bench writes with PP_BENCH_FIXTURES_OUT), the same disc robot, the same range (step).
// OMPL checks motions by sampling (DiscreteMotionValidator, default resolution 1% of the
// space extent); pp-sampling checks them exactly. Prints the same columns as the Rust summary.
#include <ompl/config.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/rrt/RRT.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/geometric/planners/rrt/InformedRRTstar.h>
#include <ompl/geometric/planners/informedtrees/BITstar.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

namespace ob = ompl::base;
namespace og = ompl::geometric;

struct Fixture {
  std::string name;
  double bounds[4], radius, step, query[4];
  std::vector<std::array<double, 4>> rects;
  std::vector<std::array<double, 3>> circles;
};

static bool disc_free(const Fixture &f, double x, double y) {
  for (auto &r : f.rects) {
    double dx = std::max({r[0] - x, x - r[2], 0.0}), dy = std::max({r[1] - y, y - r[3], 0.0});
    if (std::hypot(dx, dy) <= f.radius) return false;
  }
  for (auto &c : f.circles)
    if (std::hypot(x - c[0], y - c[1]) <= c[2] + f.radius) return false;
  return true;
}

static double median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

int main(int argc, char **argv) {
  if (argc < 2) { std::cerr << "usage: ompl_peer FIXTURES [SEEDS] [BUDGET_MS]\n"; return 2; }
  int seeds = argc > 2 ? std::atoi(argv[2]) : 21;
  double budget = (argc > 3 ? std::atof(argv[3]) : 50.0) / 1000.0;
  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
  ompl::RNG::setSeed(1);
  std::ifstream in(argv[1]);
  std::vector<Fixture> fixtures;
  std::string line;
  Fixture cur;
  while (std::getline(in, line)) {
    std::istringstream s(line);
    std::string k;
    s >> k;
    if (k == "fixture") { cur = Fixture(); s >> cur.name; }
    else if (k == "bounds") s >> cur.bounds[0] >> cur.bounds[1] >> cur.bounds[2] >> cur.bounds[3];
    else if (k == "robot") { std::string st; s >> cur.radius >> st >> cur.step; }
    else if (k == "query") s >> cur.query[0] >> cur.query[1] >> cur.query[2] >> cur.query[3];
    else if (k == "rect") { std::array<double, 4> r; s >> r[0] >> r[1] >> r[2] >> r[3]; cur.rects.push_back(r); }
    else if (k == "circle") { std::array<double, 3> c; s >> c[0] >> c[1] >> c[2]; cur.circles.push_back(c); }
    else if (k == "end") fixtures.push_back(cur);
  }
  std::printf("OMPL %d.%d.%d, budget %.0f ms for the optimising planners\n", OMPL_MAJOR_VERSION, OMPL_MINOR_VERSION,
              OMPL_PATCH_VERSION, budget * 1000);
  std::printf("fixture      planner            solved  median_first_solution_us  median_final_cost  median_time_us\n");
  const char *names[] = {"RRT", "RRTConnect", "RRTstar+", "InformedRRTstar+", "BITstar+"};
  for (auto &f : fixtures) {
    for (int p = 0; p < 5; ++p) {
      std::vector<double> first, cost, total;
      int solved = 0;
      for (int seed = 0; seed < seeds; ++seed) {
        auto space = std::make_shared<ob::RealVectorStateSpace>(2);
        ob::RealVectorBounds b(2);
        b.setLow(0, f.bounds[0]); b.setLow(1, f.bounds[1]); b.setHigh(0, f.bounds[2]); b.setHigh(1, f.bounds[3]);
        space->setBounds(b);
        og::SimpleSetup ss(space);
        const Fixture *fp = &f;
        ss.setStateValidityChecker([fp](const ob::State *st) {
          auto *v = st->as<ob::RealVectorStateSpace::StateType>();
          return disc_free(*fp, v->values[0], v->values[1]);
        });
        ob::ScopedState<> start(space), goal(space);
        start[0] = f.query[0]; start[1] = f.query[1]; goal[0] = f.query[2]; goal[1] = f.query[3];
        ss.setStartAndGoalStates(start, goal, 1e-9);
        auto si = ss.getSpaceInformation();
        bool optimising = p >= 2;
        if (optimising) {
          auto obj = std::make_shared<ob::PathLengthOptimizationObjective>(si);
          obj->setCostThreshold(ob::Cost(0.0));  // never "good enough": use the whole budget
          ss.setOptimizationObjective(obj);
        }
        ob::PlannerPtr planner;
        switch (p) {
          case 0: { auto q = std::make_shared<og::RRT>(si); q->setRange(f.step); planner = q; break; }
          case 1: { auto q = std::make_shared<og::RRTConnect>(si); q->setRange(f.step); planner = q; break; }
          case 2: { auto q = std::make_shared<og::RRTstar>(si); q->setRange(f.step); planner = q; break; }
          case 3: { auto q = std::make_shared<og::InformedRRTstar>(si); q->setRange(f.step); planner = q; break; }
          default: planner = std::make_shared<og::BITstar>(si);
        }
        ss.setPlanner(planner);
        ss.setup();
        double t_first = NAN;
        if (optimising) {
          auto t0 = std::chrono::steady_clock::now();
          ss.getProblemDefinition()->setIntermediateSolutionCallback(
              [&](const ob::Planner *, const std::vector<const ob::State *> &, const ob::Cost) {
                if (std::isnan(t_first))
                  t_first = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
              });
        }
        auto t0 = std::chrono::steady_clock::now();
        auto status = ss.solve(optimising ? budget : 10.0);
        double us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
        total.push_back(us);
        if (status == ob::PlannerStatus::EXACT_SOLUTION) {
          ++solved;
          first.push_back(optimising && !std::isnan(t_first) ? t_first : us);
          cost.push_back(ss.getSolutionPath().length());
        }
      }
      std::printf("%-12s %-18s %3d/%-3d %24.0f %18.3f %15.0f\n", f.name.c_str(), names[p], solved, seeds, median(first),
                  median(cost), median(total));
    }
  }
}
