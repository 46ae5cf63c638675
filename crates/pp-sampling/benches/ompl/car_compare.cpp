// OMPL peer for pp-sampling's benches/car_compare.rs: the same car problems (read from the file
// the Rust bench writes), OMPL's RRTstar and BITstar with their own defaults on its
// DubinsStateSpace and ReedsSheppStateSpace, the path-length objective (OMPL's curve metric),
// and the same collision rule as pp-sampling's CarSpace: the footprint grown by the sweep margin
// m keeps off every rectangle and inside the bounds; a motion is the shortest curve OMPL picks,
// checked at poses at most 2m / (1 + |k| reach) apart on each of its segments (k = 0 on lines,
// 1/R on arcs), both ends included -- pp-geometry's SweptFootprint rule, so both sides check the
// same poses of the same curves. Prints the rows of the Rust bench.
#include <ompl/config.h>
#include <ompl/base/MotionValidator.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/spaces/DubinsStateSpace.h>
#include <ompl/base/spaces/ReedsSheppStateSpace.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/informedtrees/BITstar.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>
#include <algorithm>
#include <array>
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

struct Problem {
  std::string name;
  std::vector<double> bounds, footprint, start, goal;
  double radius = 1, margin = 0.05;
  std::vector<std::array<double, 4>> rects;
};

using V2 = std::array<double, 2>;
static double dot(V2 a, V2 b) { return a[0] * b[0] + a[1] * b[1]; }
static V2 sub(V2 a, V2 b) { return {a[0] - b[0], a[1] - b[1]}; }
static double point_segment(V2 p, V2 a, V2 b) {
  V2 ab = sub(b, a);
  double l2 = dot(ab, ab), t = l2 == 0 ? 0 : std::clamp(dot(sub(p, a), ab) / l2, 0.0, 1.0);
  return std::hypot(p[0] - (a[0] + ab[0] * t), p[1] - (a[1] + ab[1] * t));
}

// Whether the footprint at (x, y, yaw) grown by the margin is free.
static bool pose_free(const Problem &f, double x, double y, double yaw) {
  double l = f.footprint[0], w = f.footprint[1], r = f.footprint[2], m = f.margin;
  double c = std::cos(yaw), s = std::sin(yaw);
  V2 k[4];
  double uv[4][2] = {{-r, -w / 2}, {l - r, -w / 2}, {l - r, w / 2}, {-r, w / 2}};
  for (int i = 0; i < 4; ++i) k[i] = {x + c * uv[i][0] - s * uv[i][1], y + s * uv[i][0] + c * uv[i][1]};
  for (auto &p : k)
    if (p[0] - m < f.bounds[0] || p[0] + m > f.bounds[2] || p[1] - m < f.bounds[1] || p[1] + m > f.bounds[3])
      return false;
  for (auto &b : f.rects) {
    V2 q[4] = {{b[0], b[1]}, {b[2], b[1]}, {b[2], b[3]}, {b[0], b[3]}};
    // Overlap (separating axes): collides.
    V2 axes[4] = {{1, 0}, {0, 1}, {c, s}, {-s, c}};
    bool separated = false;
    for (auto &ax : axes) {
      double a0 = INFINITY, a1 = -INFINITY, b0 = INFINITY, b1 = -INFINITY;
      for (auto &p : k) { double v = dot(p, ax); a0 = std::min(a0, v); a1 = std::max(a1, v); }
      for (auto &p : q) { double v = dot(p, ax); b0 = std::min(b0, v); b1 = std::max(b1, v); }
      if (a1 < b0 || b1 < a0) { separated = true; break; }
    }
    if (!separated) return false;
    // Disjoint convex polygons: their distance is a vertex-to-edge distance.
    double d = INFINITY;
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j) {
        d = std::min(d, point_segment(k[i], q[j], q[(j + 1) % 4]));
        d = std::min(d, point_segment(q[j], k[i], k[(i + 1) % 4]));
      }
    if (d <= m) return false;
  }
  return true;
}

// Drives (x, y, yaw) by signed length d with curvature kappa (closed form).
static void drive(double &x, double &y, double &yaw, double d, double kappa) {
  if (kappa == 0) { x += d * std::cos(yaw); y += d * std::sin(yaw); return; }
  double t1 = yaw + d * kappa;
  x += (std::sin(t1) - std::sin(yaw)) / kappa;
  y += (std::cos(yaw) - std::cos(t1)) / kappa;
  yaw = t1;
}

class SweptMotion : public ob::MotionValidator {
 public:
  SweptMotion(const ob::SpaceInformationPtr &si, const Problem *f, bool rs) : ob::MotionValidator(si), f_(f), rs_(rs) {
    double l = f->footprint[0], w = f->footprint[1], r = f->footprint[2];
    reach_ = std::hypot(std::max(r, l - r), w / 2);
  }
  bool checkMotion(const ob::State *s1, const ob::State *s2) const override {
    auto *a = s1->as<ob::SE2StateSpace::StateType>();
    double x = a->getX(), y = a->getY(), yaw = a->getYaw(), R = f_->radius;
    // Segments as (signed length, curvature), from OMPL's own choice of word.
    std::vector<std::pair<double, double>> segs;
    if (rs_) {
      auto p = si_->getStateSpace()->as<ob::ReedsSheppStateSpace>()->reedsShepp(s1, s2);
      for (int i = 0; i < 5; ++i) {
        if (p.type_[i] == ob::ReedsSheppStateSpace::RS_NOP || p.length_[i] == 0) continue;
        double k = p.type_[i] == ob::ReedsSheppStateSpace::RS_LEFT ? 1 / R
                   : p.type_[i] == ob::ReedsSheppStateSpace::RS_RIGHT ? -1 / R : 0;
        segs.push_back({p.length_[i] * R, k});
      }
    } else {
      auto p = si_->getStateSpace()->as<ob::DubinsStateSpace>()->dubins(s1, s2);
      for (int i = 0; i < 3; ++i) {
        if (p.length_[i] == 0) continue;
        double k = p.type_[i] == ob::DubinsStateSpace::DUBINS_LEFT ? 1 / R
                   : p.type_[i] == ob::DubinsStateSpace::DUBINS_RIGHT ? -1 / R : 0;
        segs.push_back({p.length_[i] * R, k});
      }
    }
    if (!pose_free(*f_, x, y, yaw)) return false;
    for (auto [d, k] : segs) {
      double h = 2 * f_->margin / (1 + std::abs(k) * reach_);
      int n = std::max(1, (int)std::ceil(std::abs(d) / h));
      double x0 = x, y0 = y, t0 = yaw;
      for (int i = 1; i <= n; ++i) {
        double px = x0, py = y0, pt = t0;
        drive(px, py, pt, d * i / n, k);
        if (!pose_free(*f_, px, py, pt)) return false;
      }
      drive(x, y, yaw, d, k);
    }
    return true;
  }
  bool checkMotion(const ob::State *s1, const ob::State *s2, std::pair<ob::State *, double> &last) const override {
    bool ok = checkMotion(s1, s2);
    if (!ok) { si_->copyState(last.first, s1); last.second = 0; }
    return ok;
  }

 private:
  const Problem *f_;
  bool rs_;
  double reach_;
};

static double median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

static std::vector<double> nums(std::istringstream &s) {
  std::vector<double> v;
  double x;
  while (s >> x) v.push_back(x);
  return v;
}

int main(int argc, char **argv) {
  if (argc < 2) { std::cerr << "usage: car_compare PROBLEMS [SEEDS] [BUDGET_S]\n"; return 2; }
  int seeds = argc > 2 ? std::atoi(argv[2]) : 10;
  double budget = argc > 3 ? std::atof(argv[3]) : 1.0;
  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
  std::ifstream in(argv[1]);
  std::vector<Problem> problems;
  std::string line;
  Problem cur;
  while (std::getline(in, line)) {
    std::istringstream s(line);
    std::string k;
    s >> k;
    if (k == "problem") { cur = Problem(); s >> cur.name; }
    else if (k == "bounds") cur.bounds = nums(s);
    else if (k == "footprint") cur.footprint = nums(s);
    else if (k == "radius") s >> cur.radius;
    else if (k == "margin") s >> cur.margin;
    else if (k == "start") cur.start = nums(s);
    else if (k == "goal") cur.goal = nums(s);
    else if (k == "rect") { auto v = nums(s); cur.rects.push_back({v[0], v[1], v[2], v[3]}); }
    else if (k == "end") problems.push_back(cur);
  }
  std::printf("OMPL %d.%d.%d, defaults, %d seeds, %.1f s per run\n", OMPL_MAJOR_VERSION, OMPL_MINOR_VERSION,
              OMPL_PATCH_VERSION, seeds, budget);
  std::printf("| problem | space | planner | solved | median first solution (ms) | median cost after the budget |\n");
  std::printf("|---|---|---|---|---|---|\n");
  const char *names[] = {"RRTstar", "BITstar"};
  for (auto &f : problems) {
    for (int rs = 0; rs < 2; ++rs) {
      for (int p = 0; p < 2; ++p) {
        std::vector<double> first, cost;
        int solved = 0;
        for (int seed = 0; seed < seeds; ++seed) {
          ompl::RNG::setSeed(seed + 1);
          ob::StateSpacePtr space;
          if (rs) space = std::make_shared<ob::ReedsSheppStateSpace>(f.radius);
          else space = std::make_shared<ob::DubinsStateSpace>(f.radius);
          ob::RealVectorBounds b(2);
          b.setLow(0, f.bounds[0]); b.setLow(1, f.bounds[1]); b.setHigh(0, f.bounds[2]); b.setHigh(1, f.bounds[3]);
          space->as<ob::SE2StateSpace>()->setBounds(b);
          og::SimpleSetup ss(space);
          const Problem *fp = &f;
          ss.setStateValidityChecker([fp, space](const ob::State *st) {
            auto *s = st->as<ob::SE2StateSpace::StateType>();
            return space->satisfiesBounds(st) && pose_free(*fp, s->getX(), s->getY(), s->getYaw());
          });
          auto si = ss.getSpaceInformation();
          si->setMotionValidator(std::make_shared<SweptMotion>(si, fp, rs == 1));
          ob::ScopedState<ob::SE2StateSpace> start(space), goal(space);
          start->setXY(f.start[0], f.start[1]); start->setYaw(f.start[2]);
          goal->setXY(f.goal[0], f.goal[1]); goal->setYaw(f.goal[2]);
          ss.setStartAndGoalStates(start, goal);
          auto obj = std::make_shared<ob::PathLengthOptimizationObjective>(si);
          obj->setCostThreshold(ob::Cost(0.0));  // never "good enough": use the whole budget
          ss.setOptimizationObjective(obj);
          ob::PlannerPtr planner;
          if (p == 0) planner = std::make_shared<og::RRTstar>(si);
          else planner = std::make_shared<og::BITstar>(si);
          ss.setPlanner(planner);
          ss.setup();
          std::vector<double> history;
          auto t0 = std::chrono::steady_clock::now();
          ss.getProblemDefinition()->setIntermediateSolutionCallback(
              [&](const ob::Planner *, const std::vector<const ob::State *> &, const ob::Cost) {
                history.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
              });
          t0 = std::chrono::steady_clock::now();
          auto status = ss.solve(budget);
          if (status == ob::PlannerStatus::EXACT_SOLUTION) {
            ++solved;
            first.push_back(history.empty() ? NAN : history.front() / 1000);
            cost.push_back(ss.getSolutionPath().length());
          }
        }
        std::printf("| %s | %s | %s | %d/%d | %.1f | %.3f |\n", f.name.c_str(), rs ? "ReedsShepp" : "Dubins", names[p],
                    solved, seeds, median(first), median(cost));
        std::fflush(stdout);
      }
    }
  }
}
