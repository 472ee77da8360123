#include <cmath>
#include <limits>
#include <string>

#include <gtest/gtest.h>

#include "pdmls/core/error.hpp"
#include "pdmls/fit/status.hpp"
#include "pdmls/fit/weight.hpp"

namespace pdmls {
namespace {

const Weight kAll[] = {{WeightKind::exponential, 0.4},
                       {WeightKind::exponential_shifted, 0.4},
                       {WeightKind::cubic_spline, 0.4},
                       {WeightKind::quartic_spline, 0.4}};

TEST(Weight, CubicSplineValuesOfEq28) {
  const Weight w{WeightKind::cubic_spline};
  EXPECT_DOUBLE_EQ(w(0.0), 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(w(0.5), 1.0 / 6.0);
  EXPECT_DOUBLE_EQ(w(0.25), 2.0 / 3.0 - 4.0 / 16 + 4.0 / 64);
  EXPECT_DOUBLE_EQ(w(0.75), 4.0 / 3.0 - 3.0 + 4.0 * 0.5625 - 4.0 / 3.0 * 0.421875);
  EXPECT_NEAR(w(1.0), 0.0, 1e-15);
  EXPECT_EQ(w(1.0 + 1e-12), 0.0);
  EXPECT_EQ(w(3.0), 0.0);
}

TEST(Weight, QuarticSplineValuesOfEq29) {
  const Weight w{WeightKind::quartic_spline};
  EXPECT_DOUBLE_EQ(w(0.0), 1.0);
  EXPECT_DOUBLE_EQ(w(0.5), 1.0 - 1.5 + 1.0 - 3.0 / 16);
  EXPECT_NEAR(w(1.0), 0.0, 1e-15);
  EXPECT_EQ(w(1.5), 0.0);
}

TEST(Weight, ExponentialOfEq27IsTruncatedAndJumpsAtOne) {
  for (const double alpha : {0.2, 0.4, 0.5}) {
    const Weight w{WeightKind::exponential, alpha};
    EXPECT_DOUBLE_EQ(w(0.0), 1.0);
    EXPECT_DOUBLE_EQ(w(0.3), std::exp(-(0.3 / alpha) * (0.3 / alpha)));
    const double jump = std::exp(-1.0 / (alpha * alpha));
    EXPECT_NEAR(w(1.0), jump, 1e-14 * jump) << "alpha " << alpha;
    EXPECT_GT(w(1.0), 0.0) << "alpha " << alpha;  // discontinuous: w(1) != 0 ...
    EXPECT_EQ(w(std::nextafter(1.0, 2.0)), 0.0);  // ... and 0 just beyond
  }
}

TEST(Weight, ShiftedExponentialAndSplinesAreContinuousAtOne) {
  const double below = 1.0 - 1e-9;
  const double above = 1.0 + 1e-9;
  for (const Weight& w : kAll) {
    if (w.kind == WeightKind::exponential) continue;
    EXPECT_NEAR(w(1.0), 0.0, 1e-15) << w.name();
    EXPECT_NEAR(w(below), 0.0, 1e-8) << w.name();
    EXPECT_EQ(w(above), 0.0) << w.name();
  }
  // and the truncated one is not
  const Weight truncated{WeightKind::exponential, 0.5};
  EXPECT_GT(truncated(below), 0.018);
}

TEST(Weight, ShiftedExponentialIsOneAtZeroAndAccurateForLargeAlpha) {
  for (const double alpha : {0.01, 0.05, 0.2, 0.4, 1.0, 3.0, 1e3, 1e6}) {
    const Weight w{WeightKind::exponential_shifted, alpha};
    EXPECT_NEAR(w(0.0), 1.0, 1e-14) << "alpha " << alpha;
    // For large alpha the shifted exponential tends to 1 - d^2.
    if (alpha >= 1e3) {
      EXPECT_NEAR(w(0.6), 1.0 - 0.36, 1e-6) << "alpha " << alpha;
    }
    const double e1 = std::exp(-1.0 / (alpha * alpha));
    if (alpha <= 3.0) {
      EXPECT_NEAR(w(0.6), (std::exp(-0.36 / (alpha * alpha)) - e1) / (1 - e1), 1e-13) << "alpha " << alpha;
    }
    EXPECT_TRUE(std::isfinite(w(0.0)) && std::isfinite(w(0.999))) << "alpha " << alpha;
  }
}

TEST(Weight, DerivativeMatchesCentralDifferences) {
  const double h = 1e-6;
  for (const Weight& w : kAll) {
    for (const double d : {0.05, 0.2, 0.35, 0.49, 0.51, 0.7, 0.9, 0.98}) {
      const double fd = (w(d + h) - w(d - h)) / (2 * h);
      EXPECT_NEAR(w.derivative(d), fd, 1e-7) << w.name() << " at d = " << d;
    }
    EXPECT_EQ(w.derivative(1.5), 0.0) << w.name();
  }
  // One-sided at the breakpoint d = 1: the left derivative.
  const Weight cubic{WeightKind::cubic_spline};
  EXPECT_NEAR(cubic.derivative(1.0), 0.0, 1e-15);
  const Weight exp04{WeightKind::exponential, 0.4};
  EXPECT_NEAR(exp04.derivative(1.0), (exp04(1.0) - exp04(1.0 - h)) / h, 1e-5);
}

TEST(Weight, NamesRoundTripThroughParse) {
  for (const Weight& w : kAll) {
    const Weight back = Weight::parse(w.name(), 0.3);
    EXPECT_EQ(back.kind, w.kind) << w.name();
    EXPECT_EQ(back.alpha, 0.3);
  }
  EXPECT_EQ(Weight{WeightKind::cubic_spline}.name(), "cubic-spline");
  EXPECT_EQ(Weight{WeightKind::exponential_shifted}.name(), "exponential-shifted");
  EXPECT_TRUE(Weight{WeightKind::exponential}.uses_alpha());
  EXPECT_TRUE(Weight{WeightKind::exponential_shifted}.uses_alpha());
  EXPECT_FALSE(Weight{WeightKind::quartic_spline}.uses_alpha());
}

TEST(Weight, ParseErrorsNameTheBadValueAndTheValidNames) {
  try {
    (void)Weight::parse("gaussian");
    FAIL() << "no throw";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::input);
    const std::string what = e.what();
    EXPECT_NE(what.find("gaussian"), std::string::npos) << what;
    for (const char* valid : {"exponential", "exponential-shifted", "cubic-spline", "quartic-spline"})
      EXPECT_NE(what.find(valid), std::string::npos) << what;
  }
  for (const double alpha : {0.0, -0.4, std::numeric_limits<double>::quiet_NaN()}) {
    EXPECT_THROW((void)Weight::parse("exponential", alpha), Error) << alpha;
    EXPECT_THROW((void)Weight::parse("exponential-shifted", alpha), Error) << alpha;
    EXPECT_NO_THROW((void)Weight::parse("cubic-spline", alpha)) << "splines ignore alpha";
  }
  try {
    (void)Weight::parse("exponential", -0.25);
    FAIL() << "no throw";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("-0.25"), std::string::npos) << e.what();
  }
}

TEST(FitStatus, NamesAreTheDocumentedOnes) {
  EXPECT_STREQ(to_string(FitStatus::ok), "ok");
  EXPECT_STREQ(to_string(FitStatus::too_few_neighbours), "too_few_neighbours");
  EXPECT_STREQ(to_string(FitStatus::singular), "singular");
  EXPECT_STREQ(to_string(FitStatus::ill_conditioned), "ill_conditioned");
}

}  // namespace
}  // namespace pdmls
