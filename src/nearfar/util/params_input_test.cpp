// Parameter input that once escaped as an nlohmann exception instead of an Error (found by the
// set_params fuzz target): --set keys that collide with the hidden location members, and values
// whose bytes are not UTF-8 printed in a message.
#include <gtest/gtest.h>

#include <string>

#include "nearfar/util/json.h"
#include "nearfar/util/params.h"

namespace nearfar {
namespace {

TEST(ParamsInput, SetKeysWithControlCharactersAreErrors) {
  EXPECT_THROW(parse_key_values({std::string(kObjectLineKey) + "=3"}), Error);
  EXPECT_THROW(parse_key_values({std::string(kLinesKey) + "=x"}), Error);
  EXPECT_THROW(parse_key_values({"max\tdepth=3"}), Error);
  EXPECT_EQ(parse_key_values({"max_depth=3"})["max_depth"], 3);
}

TEST(ParamsInput, HiddenNamesOfTheWrongTypeGiveNoLocationInsteadOfThrowing) {
  Json object = Json::object();
  object[kObjectLineKey] = "not a line";
  object[kLinesKey] = Json::object({{"a", "not a line"}});
  object["a"] = 1;
  EXPECT_EQ(location_of(object, "a", "f").str(), "f");
  EXPECT_EQ(location_of(object, "f").str(), "f");
}

TEST(ParamsInput, JsonFilesMayNotUseTheHiddenNames) {
  try {
    parse_json("{\n\"a\": 1,\n\"\\u0001line\": 2}", "s.json");
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("s.json:3: the key"), std::string::npos) << e.what();
  }
}

TEST(ParamsInput, MessagesPrintValuesThatAreNotUtf8) {
  const Json object = parse_key_values({"n=\xff\xfe"});
  Params params(object, "--set", "path");
  try {
    params.get_int("n", 1, 0, 10);
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("path.n: expected an integer, got \"\xEF\xBF\xBD\xEF\xBF\xBD\""),
              std::string::npos)
        << e.what();
  }
  EXPECT_EQ(json_text(Json("\xff")), "\"\xEF\xBF\xBD\"");
}

}  // namespace
}  // namespace nearfar
