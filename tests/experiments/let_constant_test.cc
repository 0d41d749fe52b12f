#include "experiments/let_constant.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <vector>

#include "base/input_error.h"
#include "tests/support/error_message.h"

namespace ltldmp::experiments {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

std::string ParseError(const std::string& argument) {
  SCOPED_TRACE("argument: " + argument);
  return ::ltldmp::test::ThrowMessage<base::InputError>([&] { ParseLetConstant(argument); });
}

TraceData TraceWithSignalP() {
  TraceData data;
  data.signature.AddSignal("p", 2);
  data.trace = learn::ltl::MakeZeroTrace(data.signature, 3);
  return data;
}

TEST(ParseLetConstant, ParsesVectorsAndScalars) {
  const LetConstant point = ParseLetConstant("o2=0.5,-1e-3");
  EXPECT_EQ(point.name, "o2");
  EXPECT_THAT(point.values, ElementsAre(0.5, -1e-3));
  const LetConstant scalar = ParseLetConstant("_limit=+7");
  EXPECT_EQ(scalar.name, "_limit");
  EXPECT_THAT(scalar.values, ElementsAre(7.0));
  EXPECT_THAT(ParseLetConstant("g=1, 2 ,3").values, ElementsAre(1.0, 2.0, 3.0));
}

TEST(ParseLetConstant, MissingEqualsIsAnError) {
  EXPECT_EQ(ParseError("o2"), "--let 'o2': expected NAME=v1,v2,... (e.g. o2=0.5,0.5), got no '='");
}

TEST(ParseLetConstant, BadNameIsAnError) {
  EXPECT_EQ(ParseError("=1"),
            "--let '=1': expected a NAME before '=' (a letter or '_' followed by letters, "
            "digits or '_'), got ''");
  EXPECT_THAT(ParseError("2o=1"), HasSubstr("got '2o'"));
  EXPECT_THAT(ParseError("p.0=1"), HasSubstr("got 'p.0'"));
}

TEST(ParseLetConstant, BadNumberIsAnError) {
  EXPECT_EQ(ParseError("o2=0.5,x"), "--let 'o2=0.5,x': value 2: expected a number, got 'x'");
  EXPECT_EQ(ParseError("o2="), "--let 'o2=': value 1: expected a number, got an empty field");
  EXPECT_EQ(ParseError("o2=1,"), "--let 'o2=1,': value 2: expected a number, got an empty field");
  EXPECT_THAT(ParseError("o2=1e999"), HasSubstr("value 1: expected a number within the range"));
}

TEST(ParseLetConstant, NanAndInfAreErrors) {
  EXPECT_EQ(ParseError("o2=nan,1"),
            "--let 'o2=nan,1': value 1: expected a finite number (no NaN or Inf), got 'nan'");
  EXPECT_THAT(ParseError("o2=1,-inf"), HasSubstr("value 2: expected a finite number"));
}

TEST(AddLetConstants, AddsConstantsWithTheirDimensions) {
  TraceData data = TraceWithSignalP();
  AddLetConstants({ParseLetConstant("o2=0.5,0.25"), ParseLetConstant("r=3")}, "t.csv", &data);
  ASSERT_EQ(data.signature.constants().size(), 2u);
  EXPECT_EQ(data.signature.constants()[0].name, "o2");
  EXPECT_EQ(data.signature.constants()[0].dim, 2);
  EXPECT_EQ(data.signature.constants()[1].dim, 1);
  ASSERT_EQ(data.trace.constants.size(), 2u);
  EXPECT_EQ(data.trace.constants[0](1), 0.25);
  EXPECT_EQ(data.trace.constants[1](0), 3);
}

TEST(AddLetConstants, NameOfASignalIsAnError) {
  TraceData data = TraceWithSignalP();
  try {
    AddLetConstants({ParseLetConstant("o=1"), ParseLetConstant("p=1,2")}, "t.csv", &data);
    FAIL() << "no error";
  } catch (const base::InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "--let p: expected a name that is not a signal of the trace, got 'p', a signal "
              "(column) of t.csv");
  }
  EXPECT_TRUE(data.signature.constants().empty()) << "a failed call must not change the data";
  EXPECT_TRUE(data.trace.constants.empty());
}

TEST(AddLetConstants, NameGivenTwiceIsAnError) {
  TraceData data = TraceWithSignalP();
  try {
    AddLetConstants({ParseLetConstant("o=1"), ParseLetConstant("o=2")}, "t.csv", &data);
    FAIL() << "no error";
  } catch (const base::InputError& e) {
    EXPECT_EQ(std::string(e.what()), "--let o: expected each constant name once, got 'o' twice");
  }
}

}  // namespace
}  // namespace ltldmp::experiments
