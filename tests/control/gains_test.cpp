// parse_gains (gains.hpp): every form `--gains` takes, and what it refuses.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "fopid/control/gains.hpp"
#include "fopid/support/errors.hpp"
#include "fopid/tuning/paper_problem.hpp"
#include "support/test_support.hpp"

namespace fopid {
namespace {

using ::testing::HasSubstr;
using testing_support::TempDir;
using testing_support::write_file;

const Gains kGains{5, 0, 3, 0.9, 0.4};

TEST(ParseGains, NamesAndTheBareFiveValuesInTheOrderKpKiKdAB) {
  EXPECT_EQ(parse_gains("paper", "--gains", paper_gains_names()), paper_optimal_gains());
  EXPECT_EQ(parse_gains("initial", "--gains", paper_gains_names()), paper_initial_gains());
  // The names are the caller's: the control layer knows no paper.
  EXPECT_THAT([] { parse_gains("paper"); }, ::testing::ThrowsMessage<InputError>(HasSubstr("paper: file not found")));
  EXPECT_THAT([] { parse_gains(""); }, ::testing::ThrowsMessage<InputError>(HasSubstr(
                                           "gains = \"\": expected Kp=..,Ki=..,Kd=..,a=..,b=.., five values")));
  EXPECT_EQ(parse_gains("b=0.4,a=0.9,Kd=3,Ki=0,Kp=5"), kGains);
  EXPECT_EQ(parse_gains("5,0,3,0.9,0.4"), kGains);
  EXPECT_EQ(parse_gains(" 5, 0, 3, 0.9, 0.4 "), kGains);
  EXPECT_EQ(parse_gains("5.7632,0.005596,3.296,0.893,0.394"), paper_optimal_gains());
}

TEST(ParseGains, ABareListOfAnotherLengthOrWithANonNumberIsRefusedNamingTheRule) {
  EXPECT_THAT([] { parse_gains("5,0,3,0.9", "--gains"); },
              ::testing::ThrowsMessage<InputError>(
                  HasSubstr("--gains = \"5,0,3,0.9\": expected five values Kp,Ki,Kd,a,b (e.g. 5,0,3,0.9,0.4), got 4")));
  EXPECT_THAT([] { parse_gains("5,0,3,0.9,0.4,1"); }, ::testing::ThrowsMessage<InputError>(HasSubstr("got 6")));
  EXPECT_THAT([] { parse_gains("5,0,x,0.9,0.4", "--initial"); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("--initial Kd = \"x\"")));
}

TEST(ParseGains, FilesOfEveryKindThatHoldGains) {
  TempDir dir;
  write_file(dir.file("plain.json"), R"({"Kp": 5, "Ki": 0, "Kd": 3, "a": 0.9, "b": 0.4})");
  write_file(dir.file("exported.json"),
             R"({"Kp": 5, "Ki": 0, "Kd": 3, "a": 0.9, "b": 0.4, "tuned": {"result": "r.json", "interrupted": true}})");
  write_file(dir.file("metrics.json"), R"({"schema": "fopid-tune/simulation/1",
      "gains": {"Kp": 5, "Ki": 0, "Kd": 3, "a": 0.9, "b": 0.4}, "settings": {}, "scenarios": {}, "total_cost": 1})");
  write_file(dir.file("result.json"),
             R"({"schema": "fopid-tune/result/1", "table1": {"optimal": {"Kp": 5, "Ki": 0, "Kd": 3, "a": 0.9, "b": 0.4}}})");
  for (const char* name : {"plain.json", "exported.json", "metrics.json", "result.json"}) {
    EXPECT_EQ(parse_gains(dir.file(name)), kGains) << name;
  }
  // A file whose name looks like a list is still a file.
  write_file(dir.file("1,2,3"), R"({"Kp": 5, "Ki": 0, "Kd": 3, "a": 0.9, "b": 0.4})");
  EXPECT_EQ(parse_gains(dir.file("1,2,3")), kGains);
}

TEST(ParseGains, BadFilesNameTheFileAndTheField) {
  TempDir dir;
  write_file(dir.file("typo.json"), R"({"Kp": 5, "Ki": 0, "Kd": 3, "a": 0.9, "b": 0.4, "tunde": {}})");
  write_file(dir.file("tuned.json"), R"({"Kp": 5, "Ki": 0, "Kd": 3, "a": 0.9, "b": 0.4, "tuned": 3})");
  write_file(dir.file("metrics.json"), R"({"gains": {"Kp": 5, "Ki": 0, "Kd": 3, "a": 0.9}, "total_cost": 1})");
  EXPECT_THAT([&] { parse_gains(dir.file("typo.json")); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("typo.json: tunde = {}: unknown field")));
  EXPECT_THAT([&] { parse_gains(dir.file("tuned.json")); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("tuned.json: tuned = 3: must be an object")));
  EXPECT_THAT([&] { parse_gains(dir.file("metrics.json")); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("metrics.json: gains: b: missing")));
  EXPECT_THAT([&] { parse_gains(dir.file("none.json")); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("none.json: file not found")));
}

}  // namespace
}  // namespace fopid
