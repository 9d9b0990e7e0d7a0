// Every subcommand walks its arguments with tools/cli/ArgCursor: a bad value names its option and
// why, exits 2 and prints the usage; nothing runs.
#include <gtest/gtest.h>

#include <string>

#include "CliRun.hpp"

using dockpilot::test::run_cli;

namespace {

void expect_refused(const std::string& args, const std::string& message) {
  const auto r = run_cli(args);
  EXPECT_EQ(r.code, 2) << args << "\n" << r.output;
  EXPECT_NE(r.output.find(message), std::string::npos) << args << "\n" << r.output;
  EXPECT_NE(r.output.find("usage: dockpilot"), std::string::npos) << args << "\n" << r.output;
}

}  // namespace

TEST(ArgCursorCli, ANonNumericCountNamesItsOption) {
  // These went through std::stoi before and said only "stoi".
  expect_refused("bench plan --json /tmp/x.json --runs abc",
                 "--runs: must be an integer, got 'abc'");
  expect_refused("bench plan --json /tmp/x.json --ompl-runs 0", "--ompl-runs: must be in [1, ");
  expect_refused("calibrate selector --out /tmp/x.json --families two",
                 "--families: must be an integer");
  expect_refused("bench clrrt --runs 1.5", "--runs: must be an integer, got '1.5'");
}

TEST(ArgCursorCli, ASeedOptionOtherThanSeedIsNamedAsItself) {
  expect_refused("simulate-online --suite 1 --planner-seed -3",
                 "--planner-seed: must be a non-negative integer, got '-3'");
  expect_refused("plan x.json --seed 12x", "--seed: must be a non-negative integer, got '12x'");
}

TEST(ArgCursorCli, NumbersOutsideTheirRangeAreRefused) {
  expect_refused("plan x.json --budget-ms 0", "--budget-ms: must be > 0, got '0'");
  expect_refused("run x.json --budget-ms nan", "--budget-ms: must be a finite number, got 'nan'");
  expect_refused("bench collision --seconds 100", "--seconds: must be in [0.05, 60], got 100");
  expect_refused("bench collision --poses 10", "--poses: must be in [1000, 100000000], got 10");
  expect_refused("simulate-online --suite 0", "--suite: must be in [1, 99999], got 0");
}

TEST(ArgCursorCli, ListsMissingValuesAndStrayArgumentsAreNamed) {
  expect_refused("bench clrrt --planners clrrt,,ompl_rrt", "--planners: empty item in");
  expect_refused("bench clrrt --planners clrrt,rrt_star", "--planners: unknown planner 'rrt_star'");
  expect_refused("render-tree x.json --svg", "--svg: missing value");
  expect_refused("plan a.json b.json", "unexpected argument 'b.json'");
  expect_refused("run a.json --fast", "unknown option '--fast'");
  expect_refused("bench plan --json /tmp/x.json --planners ''", "--planners: empty item");
}

TEST(ArgCursorCli, HelpExitsZeroWithTheUsage) {
  for (const char* cmd :
       {"plan --help", "run -h", "render-tree --help", "bench plan --help", "bench clrrt --help",
        "bench collision -h", "simulate-online --help", "calibrate selector --help"}) {
    const auto r = run_cli(cmd);
    EXPECT_EQ(r.code, 0) << cmd << "\n" << r.output;
    EXPECT_NE(r.output.find("usage: dockpilot"), std::string::npos) << cmd << "\n" << r.output;
  }
}
