#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "base/input_error.h"
#include "render/figures/plot.h"
#include "tests/support/error_message.h"

namespace ltldmp::figures {
namespace {

using ::ltldmp::test::ThrowMessage;
using ::testing::HasSubstr;

TEST(Axes, EmptySeriesIsRejectedByName) {
  Figure figure(1, 1);
  EXPECT_THAT(ThrowMessage<base::InputError>([&] {
                figure.At(0, 0).AddLine(std::vector<double>{}, std::vector<double>{}, {}, "demo");
              }),
              HasSubstr("Axes::AddLine: series 'demo' is empty; expected at least 1 point, got 0"));
}

TEST(Axes, MismatchedSizesAreRejectedByName) {
  Figure figure(1, 1);
  EXPECT_THAT(
      ThrowMessage<base::InputError>([&] {
        figure.At(0, 0).AddMarkers({1, 2, 3}, {1, 2}, {}, "patrol points");
      }),
      HasSubstr("series 'patrol points': x has 3 values but y has 2; expected equal lengths"));
  EXPECT_THAT(ThrowMessage<base::InputError>([&] {
                figure.At(0, 0).AddLinePoints(Eigen::MatrixXd::Zero(4, 3), {}, "learned");
              }),
              HasSubstr("series 'learned': matrix has 3 columns; expected 2 (x, y)"));
  EXPECT_THAT(ThrowMessage<base::InputError>([&] {
                figure.At(0, 0).AddBars({"a", "b"}, {{"spilled", {1}, {}, colors::kGrey}});
              }),
              HasSubstr("series 'spilled' has 1 values; expected 2 (one per category)"));
}

TEST(Axes, NonFiniteValueIsRejectedByNameAndIndex) {
  Figure figure(1, 1);
  EXPECT_THAT(ThrowMessage<base::InputError>([&] {
                figure.At(0, 0).AddLine({0, 1, 2}, {0, std::nan(""), 2}, {}, "demonstration");
              }),
              HasSubstr("series 'demonstration': y[1] is nan; expected a finite number"));
  EXPECT_THAT(ThrowMessage<base::InputError>([&] {
                figure.At(0, 0).AddLine({0, INFINITY}, {0, 1}, {});
              }),
              HasSubstr("series #0 (unlabelled): x[1] is inf"));
  EXPECT_THAT(ThrowMessage<base::InputError>([&] {
                figure.At(0, 0).AddBand({0, 1}, {0, 2}, {1, 1}, {}, "std");
              }),
              HasSubstr("series 'std': lo[1] = 2 is above hi[1] = 1; expected lo <= hi"));
  EXPECT_THAT(ThrowMessage<base::InputError>(
                  [&] { figure.At(0, 0).AddCircle(0, 0, -1, {}, {}, "keep-out"); }),
              HasSubstr("series 'keep-out': radius is -1; expected a finite value > 0"));
}

}  // namespace
}  // namespace ltldmp::figures
