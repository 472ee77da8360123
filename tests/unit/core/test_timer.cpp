#include <gtest/gtest.h>

#include <sstream>
#include <string>

#include "pdmls/core/timer.hpp"

namespace pdmls {
namespace {

// /proc/loadavg exists on every Linux machine this runs on: one, then three, non-negative numbers.
TEST(Timer, LoadAverageReadsOneOrThreeNumbers) {
  for (const int count : {1, 3}) {
    const std::string text = load_average(count);
    std::istringstream in(text);
    int read = 0;
    for (double value = 0.0; in >> value; ++read) EXPECT_GE(value, 0.0) << text;
    EXPECT_TRUE(in.eof()) << text;
    EXPECT_EQ(read, count) << text;
  }
}

TEST(Timer, ClocksAdvance) {
  const double wall = wall_seconds(), cpu = thread_cpu_seconds();
  volatile double sink = 0.0;
  for (int i = 0; i < 2000000; ++i) sink = sink + 1e-9 * i;
  EXPECT_GT(wall_seconds(), wall);
  EXPECT_GT(thread_cpu_seconds(), cpu);
}

}  // namespace
}  // namespace pdmls
