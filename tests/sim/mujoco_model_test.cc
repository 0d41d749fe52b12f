#include "sim/mujoco_model.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace ltldmp::sim {
namespace {

using ::testing::HasSubstr;

constexpr char kBall[] = R"(<mujoco><worldbody>
  <body name="ball" pos="0 0 1"><freejoint/><geom type="sphere" size="0.1"/></body>
</worldbody></mujoco>)";

TEST(LoadMjcfString, CompilesAndSteps) {
  MjModelPtr model = LoadMjcfString(kBall, "falling ball");
  MjDataPtr data = MakeData(*model);
  for (int i = 0; i < 100; ++i) mj_step(model.get(), data.get());
  EXPECT_LT(data->qpos[2], 1.0);  // it fell
  EXPECT_EQ(DescribeWarnings(*data), "");
}

TEST(LoadMjcfString, BadXmlNamesTheModelAndMujocosReason) {
  try {
    LoadMjcfString("<mujoco><worldbody><body><geom type='sphere'/></worldbody>", "broken scene");
    FAIL() << "expected MujocoError";
  } catch (const MujocoError& e) {
    EXPECT_THAT(e.what(), HasSubstr("broken scene: "));
    EXPECT_GT(std::string(e.what()).size(), std::string("broken scene: ").size());
  }
}

TEST(LoadMjcfString, UnknownAttributeIsReported) {
  EXPECT_THAT([] { LoadMjcfString("<mujoco><worldbody><geom bogus='1'/></worldbody></mujoco>", "m"); },
              ::testing::ThrowsMessage<MujocoError>(HasSubstr("bogus")));
}

TEST(LoadMjcfFile, MissingFileNamesThePath) {
  EXPECT_THAT([] { LoadMjcfFile("/nonexistent/scene.xml"); },
              ::testing::ThrowsMessage<MujocoError>(HasSubstr("/nonexistent/scene.xml")));
}

TEST(DescribeWarnings, NamesTheWarningAndCount) {
  MjModelPtr model = LoadMjcfString(kBall, "ball");
  MjDataPtr data = MakeData(*model);
  data->warning[mjWARN_BADQACC].number = 2;
  EXPECT_EQ(DescribeWarnings(*data), "bad number in qacc (mjWARN_BADQACC), 2 times");
}

}  // namespace
}  // namespace ltldmp::sim
