#include "render/osmesa_context.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "base/input_error.h"

namespace ltldmp::render {
namespace {

using ::testing::HasSubstr;

TEST(OsmesaContext, CreatesACurrentMesaContext) {
  OsmesaContext context(64, 48);
  EXPECT_EQ(context.width(), 64);
  EXPECT_EQ(context.height(), 48);
  EXPECT_THAT(OsmesaContext::DescribeCurrentGl(), HasSubstr("Mesa"));
}

TEST(OsmesaContext, TwoContextsCanTakeTurns) {
  OsmesaContext first(32, 32);
  OsmesaContext second(16, 16);
  EXPECT_NO_THROW(first.MakeCurrent());
  EXPECT_NO_THROW(second.MakeCurrent());
}

TEST(OsmesaContext, RejectsABadSizeWithTheValues) {
  try {
    OsmesaContext context(0, 48);
    FAIL() << "no exception";
  } catch (const base::InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("0x48"));
    EXPECT_THAT(e.what(), HasSubstr("[1, 16384]"));
  }
}

}  // namespace
}  // namespace ltldmp::render
