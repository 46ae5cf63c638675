// OMPL peer for pp-sampling's benches/ompl_compare.rs: the same problems (read from the file the
// Rust bench writes), OMPL's planners with their own defaults (range 0.2 x the space's maximum
// extent, goal bias 0.05, k-nearest RRT*, BIT*/ABIT* with 100 samples per batch, ...), and exact
// motion checks as on the Rust side: a swept disc / sphere against rectangles, circles and
// boxes (closed-form distances with an exact bounding-box early exit; segment-to-box by
// golden-section on the convex distance), and the arm's joint-space segment checked at poses no
// more than `resolution` apart in any joint, as pp-geometry's PlanarArm::motion_valid. Prints the
// same rows as the Rust bench.
//
// Each run ends on `timedPlannerTerminationCondition(budget)`, the clock read at every check as
// pp-sampling's Termination does (OMPL's `solve(double)` uses it for budgets under 1 s; for 1 s
// and more it evaluates the clock in a second thread that the end of the run joins). The
// environment variables PP_BENCH_ONLY=problem,... and PP_OMPL_PLANNERS=RRTConnect,... restrict
// the rows; PP_OMPL_DETAIL=1 prints each run's time, planner-data vertices and motion checks.
#include <ompl/config.h>
#include <ompl/base/MotionValidator.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/informedtrees/ABITstar.h>
#include <ompl/geometric/planners/informedtrees/BITstar.h>
#include <ompl/geometric/planners/rrt/InformedRRTstar.h>
#include <ompl/geometric/planners/rrt/RRT.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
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
#include <cstdlib>
#include <ompl/base/PlannerData.h>

namespace ob = ompl::base;
namespace og = ompl::geometric;

struct Problem {
  std::string name;
  int dim = 2;
  std::vector<double> lo, hi, start, goal, links;
  double radius = 0, resolution = 0, base[2] = {0, 0};
  std::vector<std::array<double, 4>> rects;
  std::vector<std::array<double, 3>> circles;
  std::vector<std::array<double, 6>> cuboids;
};

using V2 = std::array<double, 2>;
static double dot(V2 a, V2 b) { return a[0] * b[0] + a[1] * b[1]; }
static V2 sub(V2 a, V2 b) { return {a[0] - b[0], a[1] - b[1]}; }
static double cross(V2 a, V2 b) { return a[0] * b[1] - a[1] * b[0]; }
// Squared distance from p to segment a-b.
static double point_segment2(V2 p, V2 a, V2 b) {
  V2 ab = sub(b, a);
  double l2 = dot(ab, ab), t = l2 == 0 ? 0 : std::clamp(dot(sub(p, a), ab) / l2, 0.0, 1.0);
  double dx = p[0] - (a[0] + ab[0] * t), dy = p[1] - (a[1] + ab[1] * t);
  return dx * dx + dy * dy;
}
static bool segments_cross(V2 a, V2 b, V2 c, V2 d) {
  double d1 = cross(sub(b, a), sub(c, a)), d2 = cross(sub(b, a), sub(d, a));
  double d3 = cross(sub(d, c), sub(a, c)), d4 = cross(sub(d, c), sub(b, c));
  return d1 * d2 < 0 && d3 * d4 < 0;
}
// Whether segment a-b comes within `rad` of the closed rectangle (distance <= rad). The bounding
// boxes are compared first: when they are more than `rad` apart on an axis, so are the segment
// and the rectangle (an exact early exit; most pairs end there).
static bool segment_hits_rect(V2 a, V2 b, const std::array<double, 4> &r, double rad) {
  if (std::max(a[0], b[0]) < r[0] - rad || std::min(a[0], b[0]) > r[2] + rad ||
      std::max(a[1], b[1]) < r[1] - rad || std::min(a[1], b[1]) > r[3] + rad)
    return false;
  auto inside = [&](V2 p) { return p[0] >= r[0] && p[0] <= r[2] && p[1] >= r[1] && p[1] <= r[3]; };
  if (inside(a) || inside(b)) return true;
  V2 c[4] = {{r[0], r[1]}, {r[2], r[1]}, {r[2], r[3]}, {r[0], r[3]}};
  double best = INFINITY;
  for (int k = 0; k < 4; ++k) {
    V2 p = c[k], q = c[(k + 1) % 4];
    if (segments_cross(a, b, p, q)) return true;
    best = std::min({best, point_segment2(a, p, q), point_segment2(b, p, q), point_segment2(p, a, b)});
  }
  return best <= rad * rad;
}
// Whether the point p lies within `rad` of the closed rectangle.
static bool point_hits_rect(V2 p, const std::array<double, 4> &r, double rad) {
  double dx = std::max({r[0] - p[0], 0.0, p[0] - r[2]}), dy = std::max({r[1] - p[1], 0.0, p[1] - r[3]});
  return dx * dx + dy * dy <= rad * rad;
}
static double point_box(const double *p, const std::array<double, 6> &b) {
  double s = 0;
  for (int i = 0; i < 3; ++i) {
    double d = std::max({b[i] - p[i], p[i] - b[i + 3], 0.0});
    s += d * d;
  }
  return std::sqrt(s);
}
// Distance from segment a-b to a box: the distance along the segment is convex in t.
static double segment_box(const double *a, const double *b, const std::array<double, 6> &box) {
  auto f = [&](double t) {
    double p[3] = {a[0] + (b[0] - a[0]) * t, a[1] + (b[1] - a[1]) * t, a[2] + (b[2] - a[2]) * t};
    return point_box(p, box);
  };
  double lo = 0, hi = 1, g = 0.5 * (std::sqrt(5.0) - 1);
  double x1 = hi - g * (hi - lo), x2 = lo + g * (hi - lo), f1 = f(x1), f2 = f(x2);
  for (int k = 0; k < 80 && hi - lo > 1e-13; ++k) {
    if (f1 < f2) { hi = x2; x2 = x1; f2 = f1; x1 = hi - g * (hi - lo); f1 = f(x1); }
    else { lo = x1; x1 = x2; f1 = f2; x2 = lo + g * (hi - lo); f2 = f(x2); }
  }
  return std::min({f(0), f(1), f1, f2});
}

// Arm poses checked (state validity and motion checks), for PP_OMPL_DETAIL.
static unsigned long arm_poses = 0;

static bool arm_pose_free(const Problem &p, const double *q) {
  ++arm_poses;
  for (size_t i = 0; i < p.links.size(); ++i)
    if (q[i] < p.lo[0] || q[i] > p.hi[0]) return false;
  V2 prev = {p.base[0], p.base[1]};
  double angle = 0;
  for (size_t i = 0; i < p.links.size(); ++i) {
    angle += q[i];
    V2 next = {prev[0] + p.links[i] * std::cos(angle), prev[1] + p.links[i] * std::sin(angle)};
    for (auto &r : p.rects)
      if (segment_hits_rect(prev, next, r, p.radius)) return false;
    prev = next;
  }
  return true;
}

static bool state_free(const Problem &p, const double *x) {
  if (p.dim == 2) {
    V2 c = {x[0], x[1]};
    for (auto &r : p.rects)
      if (point_hits_rect(c, r, p.radius)) return false;
    for (auto &o : p.circles) {
      double dx = x[0] - o[0], dy = x[1] - o[1], rr = o[2] + p.radius;
      if (dx * dx + dy * dy <= rr * rr) return false;
    }
    return true;
  }
  if (p.dim == 3) {
    for (auto &b : p.cuboids)
      if (point_box(x, b) <= p.radius) return false;
    return true;
  }
  return arm_pose_free(p, x);
}

static bool motion_free(const Problem &p, const double *a, const double *b) {
  if (p.dim == 2) {
    V2 s = {a[0], a[1]}, t = {b[0], b[1]};
    for (auto &r : p.rects)
      if (segment_hits_rect(s, t, r, p.radius)) return false;
    for (auto &o : p.circles) {
      double rr = o[2] + p.radius;
      if (std::max(s[0], t[0]) < o[0] - rr || std::min(s[0], t[0]) > o[0] + rr ||
          std::max(s[1], t[1]) < o[1] - rr || std::min(s[1], t[1]) > o[1] + rr)
        continue;
      if (point_segment2({o[0], o[1]}, s, t) <= rr * rr) return false;
    }
    return true;
  }
  if (p.dim == 3) {
    for (auto &c : p.cuboids) {
      // Bounding boxes more than the radius apart on an axis: so are the segment and the box.
      bool apart = false;
      for (int i = 0; i < 3; ++i)
        apart = apart || std::max(a[i], b[i]) < c[i] - p.radius || std::min(a[i], b[i]) > c[i + 3] + p.radius;
      if (!apart && segment_box(a, b, c) <= p.radius) return false;
    }
    return true;
  }
  size_t n = p.links.size();
  double span = 0;
  for (size_t i = 0; i < n; ++i) span = std::max(span, std::abs(b[i] - a[i]));
  int steps = std::max(1, (int)std::ceil(span / p.resolution));
  std::vector<double> q(n);
  for (int k = 0; k <= steps; ++k) {
    double t = (double)k / steps;
    for (size_t i = 0; i < n; ++i) q[i] = a[i] + (b[i] - a[i]) * t;
    if (!arm_pose_free(p, q.data())) return false;
  }
  return true;
}

class ExactMotion : public ob::MotionValidator {
 public:
  ExactMotion(const ob::SpaceInformationPtr &si, const Problem *p) : ob::MotionValidator(si), p_(p) {}
  bool checkMotion(const ob::State *s1, const ob::State *s2) const override {
    auto *a = s1->as<ob::RealVectorStateSpace::StateType>()->values;
    auto *b = s2->as<ob::RealVectorStateSpace::StateType>()->values;
    bool ok = state_free(*p_, b) && motion_free(*p_, a, b);
    if (ok) ++valid_; else ++invalid_;
    return ok;
  }
  bool checkMotion(const ob::State *s1, const ob::State *s2, std::pair<ob::State *, double> &last) const override {
    bool ok = checkMotion(s1, s2);
    if (!ok) { si_->copyState(last.first, s1); last.second = 0; }
    return ok;
  }
 private:
  const Problem *p_;
};

// Whether the comma-separated list in environment variable `var` (absent: everything) names `name`.
static bool selected(const char *var, const std::string &name) {
  const char *list = std::getenv(var);
  if (!list) return true;
  std::istringstream s(list);
  std::string item;
  while (std::getline(s, item, ','))
    if (item == name) return true;
  return false;
}

static double median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

static std::vector<double> nums(std::istringstream &s) {
  std::vector<double> v;
  double x;
  while (s >> x) v.push_back(x);
  return v;
}

int main(int argc, char **argv) {
  if (argc < 2) { std::cerr << "usage: ompl_compare PROBLEMS [SEEDS] [BUDGET_S] [FIRST_BUDGET_S]\n"; return 2; }
  int seeds = argc > 2 ? std::atoi(argv[2]) : 10;
  double budget = argc > 3 ? std::atof(argv[3]) : 1.0, first_budget = argc > 4 ? std::atof(argv[4]) : 10.0;
  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
  std::ifstream in(argv[1]);
  std::vector<Problem> problems;
  std::string line;
  Problem cur;
  while (std::getline(in, line)) {
    std::istringstream s(line);
    std::string k;
    s >> k;
    if (k == "problem") { cur = Problem(); s >> cur.name >> cur.dim; }
    else if (k == "bounds") {
      auto v = nums(s);
      if (cur.dim == 5) { cur.lo.assign(5, v[0]); cur.hi.assign(5, v[1]); }
      else { cur.lo.assign(v.begin(), v.begin() + cur.dim); cur.hi.assign(v.begin() + cur.dim, v.end()); }
    }
    else if (k == "radius") s >> cur.radius;
    else if (k == "resolution") s >> cur.resolution;
    else if (k == "base") s >> cur.base[0] >> cur.base[1];
    else if (k == "links") cur.links = nums(s);
    else if (k == "start") cur.start = nums(s);
    else if (k == "goal") cur.goal = nums(s);
    else if (k == "rect") { auto v = nums(s); cur.rects.push_back({v[0], v[1], v[2], v[3]}); }
    else if (k == "circle") { auto v = nums(s); cur.circles.push_back({v[0], v[1], v[2]}); }
    else if (k == "cuboid") { auto v = nums(s); cur.cuboids.push_back({v[0], v[1], v[2], v[3], v[4], v[5]}); }
    else if (k == "end") problems.push_back(cur);
  }
  std::printf("OMPL %d.%d.%d, defaults, %d seeds; anytime planners %.1f s (cost also read at a tenth of it)\n",
              OMPL_MAJOR_VERSION, OMPL_MINOR_VERSION, OMPL_PATCH_VERSION, seeds, budget);
  std::printf("| problem | planner | solved | median first solution (ms) | median cost at 0.1 budget | median final cost |\n");
  std::printf("|---|---|---|---|---|---|\n");
  const char *names[] = {"RRT", "RRTConnect", "RRTstar", "InformedRRTstar", "BITstar", "ABITstar"};
  bool detail = std::getenv("PP_OMPL_DETAIL") != nullptr;
  for (auto &f : problems) {
    if (!selected("PP_BENCH_ONLY", f.name)) continue;
    for (int p = 0; p < 6; ++p) {
      if (!selected("PP_OMPL_PLANNERS", names[p])) continue;
      std::vector<double> first, c_short, c_long;
      int solved = 0;
      bool anytime = p >= 2;
      for (int seed = 0; seed < seeds; ++seed) {
        ompl::RNG::setSeed(seed + 1);
        auto space = std::make_shared<ob::RealVectorStateSpace>(f.dim);
        ob::RealVectorBounds b(f.dim);
        for (int i = 0; i < f.dim; ++i) { b.setLow(i, f.lo[i]); b.setHigh(i, f.hi[i]); }
        space->setBounds(b);
        og::SimpleSetup ss(space);
        const Problem *fp = &f;
        ss.setStateValidityChecker([fp, space](const ob::State *st) {
          auto *v = st->as<ob::RealVectorStateSpace::StateType>()->values;
          return space->satisfiesBounds(st) && state_free(*fp, v);
        });
        auto si = ss.getSpaceInformation();
        si->setMotionValidator(std::make_shared<ExactMotion>(si, fp));
        ob::ScopedState<> start(space), goal(space);
        for (int i = 0; i < f.dim; ++i) { start[i] = f.start[i]; goal[i] = f.goal[i]; }
        ss.setStartAndGoalStates(start, goal);
        if (anytime) {
          auto obj = std::make_shared<ob::PathLengthOptimizationObjective>(si);
          obj->setCostThreshold(ob::Cost(0.0));  // never "good enough": use the whole budget
          ss.setOptimizationObjective(obj);
        }
        ob::PlannerPtr planner;
        switch (p) {
          case 0: planner = std::make_shared<og::RRT>(si); break;
          case 1: planner = std::make_shared<og::RRTConnect>(si); break;
          case 2: planner = std::make_shared<og::RRTstar>(si); break;
          case 3: planner = std::make_shared<og::InformedRRTstar>(si); break;
          case 4: planner = std::make_shared<og::BITstar>(si); break;
          default: planner = std::make_shared<og::ABITstar>(si);
        }
        ss.setPlanner(planner);
        ss.setup();
        arm_poses = 0;
        std::vector<std::pair<double, double>> history;
        auto t0 = std::chrono::steady_clock::now();
        ss.getProblemDefinition()->setIntermediateSolutionCallback(
            [&](const ob::Planner *, const std::vector<const ob::State *> &, const ob::Cost c) {
              double us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
              history.push_back({us, c.value()});
            });
        t0 = std::chrono::steady_clock::now();
        auto status = ss.solve(ob::timedPlannerTerminationCondition(anytime ? budget : first_budget));
        double us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
        bool ok = status == ob::PlannerStatus::EXACT_SOLUTION;
        if (ok) {
          ++solved;
          first.push_back(anytime && !history.empty() ? history.front().first : us);
        }
        double cl = ok ? ss.getSolutionPath().length() : INFINITY;
        if (detail) {
          ob::PlannerData pd(si);
          planner->getPlannerData(pd);
          auto mv = si->getMotionValidator();
          std::printf("  %s %s seed %d: %s in %.3f ms, %u planner-data vertices, %u + %u motion checks (valid + invalid), %lu arm poses\n",
                      f.name.c_str(), names[p], seed, ok ? "solved" : "unsolved", us / 1000, pd.numVertices(),
                      mv->getValidMotionCount(), mv->getInvalidMotionCount(), arm_poses);
        }
        double cs = INFINITY;
        for (auto &h : history)
          if (h.first <= budget * 1e5) cs = std::min(cs, h.second);
        c_short.push_back(cs);
        c_long.push_back(cl);
      }
      if (anytime)
        std::printf("| %s | %s | %d/%d | %.3f | %.3f | %.3f |\n", f.name.c_str(), names[p], solved, seeds,
                    median(first) / 1000, median(c_short), median(c_long));
      else {
        std::vector<double> solved_cost;
        for (double c : c_long) if (std::isfinite(c)) solved_cost.push_back(c);
        std::printf("| %s | %s | %d/%d | %.3f | nan | %.3f |\n", f.name.c_str(), names[p], solved, seeds,
                    median(first) / 1000, median(solved_cost));
      }
      std::fflush(stdout);
    }
  }
}
