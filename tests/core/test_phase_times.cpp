// The time accounting of a run (hydra_core/base/phase_times.h; docs/cli.md#output-and-summary):
// nested phases count only their own time, the progress lines of phases over a second, and the
// summary's `time` line of the command line, whose phases add up to its wall time.
#include <gtest/gtest.h>

#include <atomic>
#include <map>
#include <mutex>
#include <regex>
#include <string>
#include <thread>
#include <vector>

#include "hydra_core/base/phase_times.h"
#include "tests/core/cli_util.h"

namespace {

using hf::PhaseScope;
using hf::PhaseTimes;

// The test clock: seconds that only the test advances.
std::atomic<double> gNow{100.0};
double testNow() { return gNow.load(); }
void advance(double s) { gNow.store(gNow.load() + s); }

class PhaseTimesTest : public ::testing::Test {
 protected:
  void SetUp() override {
    PhaseTimes::setClock(testNow);
    PhaseTimes::global().reset();
  }
  void TearDown() override {
    PhaseTimes::setProgressSink({});
    PhaseTimes::setClock(nullptr);
    PhaseTimes::global().reset();
  }
  static std::map<std::string, double> phases() {
    std::map<std::string, double> m;
    for (const auto& [name, s] : PhaseTimes::global().entries()) m[name] = s;
    return m;
  }
  // Collects the progress lines.
  void collect() {
    PhaseTimes::setProgressSink([this](const std::string& l) {
      std::lock_guard<std::mutex> g(m_);
      lines_.push_back(l);
    });
  }
  std::vector<std::string> lines() {
    std::lock_guard<std::mutex> g(m_);
    return lines_;
  }

 private:
  std::mutex m_;
  std::vector<std::string> lines_;
};

TEST_F(PhaseTimesTest, NestedScopesCountOnlyTheirOwnTime) {
  {
    PhaseScope parent("parent");
    advance(1.0);
    {
      PhaseScope child("child");
      advance(2.0);
      {
        PhaseScope grandchild("grandchild");
        advance(0.25);
      }
      advance(0.5);
    }
    advance(0.5);
    {
      PhaseScope child("child");  // a second scope of one name adds to it
      advance(0.125);
    }
  }
  auto p = phases();
  ASSERT_EQ(p.size(), 3u);
  EXPECT_DOUBLE_EQ(p["parent"], 1.5);
  EXPECT_DOUBLE_EQ(p["child"], 2.625);
  EXPECT_DOUBLE_EQ(p["grandchild"], 0.25);
  // No second counted twice: the phases add up to the parent's whole span.
  EXPECT_DOUBLE_EQ(p["parent"] + p["child"] + p["grandchild"], 4.375);
}

TEST_F(PhaseTimesTest, EntriesKeepTheFirstSeenOrderAndResetForgetsThem) {
  PhaseTimes& t = PhaseTimes::global();
  t.add("write", 1.0);
  t.add("load", 2.0);
  t.add("write", 0.5);
  auto e = t.entries();
  ASSERT_EQ(e.size(), 2u);
  EXPECT_EQ(e[0].first, "write");
  EXPECT_DOUBLE_EQ(e[0].second, 1.5);
  EXPECT_EQ(e[1].first, "load");
  EXPECT_DOUBLE_EQ(e[1].second, 2.0);
  t.reset();
  EXPECT_TRUE(t.entries().empty());
}

TEST_F(PhaseTimesTest, ScopesOnAnotherThreadDoNotNestInThisThreadsScope) {
  {
    PhaseScope a("a");
    std::thread other([] {
      advance(1.0);
      PhaseScope b("b");
      advance(1.0);
    });
    other.join();
    advance(1.0);
  }
  auto p = phases();
  EXPECT_DOUBLE_EQ(p["a"], 3.0);  // b ran meanwhile on its own thread: a's time is not reduced
  EXPECT_DOUBLE_EQ(p["b"], 1.0);
}

TEST_F(PhaseTimesTest, APhaseOverASecondGetsAProgressLineAndADoneLine) {
  collect();
  {
    PhaseScope load("load");
    {
      PhaseScope tex("textures");
      advance(0.5);
    }
    advance(0.125);
    {
      PhaseScope tex("textures");  // the next texture: the same run of the phase
      advance(0.25);
      PhaseTimes::pollProgress();
      EXPECT_TRUE(lines().empty()) << lines()[0];  // 0.75 s so far
      advance(0.75);
      PhaseTimes::pollProgress();
      EXPECT_EQ(lines(), std::vector<std::string>{"textures ... (1.5 s)"});
    }
    advance(0.25);
  }  // the run of textures ends with the scope around it; load's own 0.375 s stay silent
  {
    PhaseScope render("render");
    advance(0.5);
    {
      PhaseScope write("write");  // a checkpoint: half a second, no line
      advance(0.5);
    }
    advance(1.0);
    PhaseTimes::pollProgress();
  }
  EXPECT_EQ(lines(), (std::vector<std::string>{"textures ... (1.5 s)", "textures done in 1.5 s",
                                               "render ... (1.5 s)", "render done in 1.5 s"}));
  auto p = phases();
  EXPECT_DOUBLE_EQ(p["load"], 0.375);
  EXPECT_DOUBLE_EQ(p["textures"], 1.5);
  EXPECT_DOUBLE_EQ(p["render"], 1.5);
  EXPECT_DOUBLE_EQ(p["write"], 0.5);
}

TEST_F(PhaseTimesTest, WithoutASinkNothingIsPrinted) {
  {
    PhaseScope render("render");
    advance(2.0);
    PhaseTimes::pollProgress();
  }
  collect();  // installed after the phase ended: nothing is left to report
  PhaseTimes::pollProgress();
  EXPECT_TRUE(lines().empty());
  EXPECT_DOUBLE_EQ(phases()["render"], 2.0);
}

// The command line's summary: "time  W s wall: S1 NAME1, S2 NAME2, ..., SO other".
struct TimeLine {
  double wall = -1;
  std::vector<std::pair<std::string, double>> phases;  // "other" included, last
};

TimeLine parseTimeLine(const std::string& out) {
  TimeLine t;
  std::smatch m;
  if (!std::regex_search(out, m, std::regex(R"(\ntime +([0-9.]+) s wall:([^\n]*)\n)"))) return t;
  t.wall = std::stod(m[1]);
  const std::string items = m[2];
  const std::regex item(R"( (-?[0-9.]+) ([A-Za-z][A-Za-z ]*)(,|$))");
  for (auto it = std::sregex_iterator(items.begin(), items.end(), item); it != std::sregex_iterator(); ++it)
    t.phases.emplace_back((*it)[2], std::stod((*it)[1]));
  return t;
}

using hf::test::CliTest;
using hf::test::Result;

TEST_F(CliTest, SummaryTimeLineListsEveryPhaseAddingUpToTheWallTime) {
  REQUIRE_PLUGIN("fourier");
  for (const char* integ : {"spectral", "fourier"}) {
    Result r = run(std::string("-integrator ") + integ + " -spp 2 -width 16 -height 12 -out s.png");
    ASSERT_EQ(r.status, 0) << r.err;
    const TimeLine t = parseTimeLine(r.out);
    ASSERT_GE(t.wall, 0) << r.out;
    std::vector<std::string> names;
    for (const auto& [n, s] : t.phases) names.push_back(n);
    EXPECT_EQ(names, (std::vector<std::string>{"startup", "load", "textures", "acceleration", "M choice", "prepare",
                                               "render", "write", "other"}))
        << r.out;
    double sum = 0;
    for (size_t i = 0; i + 1 < t.phases.size(); ++i) {
      EXPECT_GE(t.phases[i].second, 0.0) << t.phases[i].first << "\n" << r.out;
      sum += t.phases[i].second;
    }
    // Each printed value is rounded to 0.01 s.
    const double rounding = 0.005 * double(t.phases.size());
    EXPECT_LE(sum, t.wall + 0.01 + rounding) << r.out;
    EXPECT_GE(t.phases.back().second, 0.0) << r.out;  // other: what no phase covered
    EXPECT_NEAR(t.phases.back().second, t.wall - sum, rounding + 0.005) << r.out;
  }
}

TEST_F(CliTest, PhasesOverASecondSayWhatTheyAreDoingUnlessQuiet) {
  REQUIRE_PLUGIN("spectral");
  // Passes until the time limit: the render phase takes most of 2 s.
  const std::string args = "-spp 1000000 -width 32 -height 32 --time-limit 2 -out p.png";
  Result r = run(args);
  ASSERT_EQ(r.status, 0) << r.err;
  const TimeLine t = parseTimeLine(r.out);
  double render = -1;
  for (const auto& [n, s] : t.phases)
    if (n == "render") render = s;
  ASSERT_GE(render, 0) << r.out;
  const bool lines = r.err.find("hydra-fourier: render ... (") != std::string::npos &&
                     r.err.find("hydra-fourier: render done in ") != std::string::npos;
  if (render >= 1.05) {
    EXPECT_TRUE(lines) << r.err;
  } else if (render < 0.95) {
    EXPECT_FALSE(lines) << r.err;
  }
  r = run(args + " --quiet");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.err.find("render ..."), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find(" done in "), std::string::npos) << r.err;
}

}  // namespace
