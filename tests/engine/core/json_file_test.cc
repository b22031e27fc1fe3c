#include "engine/core/json_file.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "engine/core/error.h"
#include "tests/test_util.h"

namespace panopose {
namespace {

using ::testing::HasSubstr;

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(JsonFile, SyntaxErrorNamesFileLineAndColumn) {
  test::TempDir tmp;
  test::WriteText(tmp / "bad.json", "{\n  \"a\": 1,\n  \"b\": tru\n}\n");
  const std::string msg = ErrorOf([&] { ReadJsonFile(tmp / "bad.json"); });
  EXPECT_THAT(msg, HasSubstr("bad.json"));
  EXPECT_THAT(msg, HasSubstr("line 3"));
}

TEST(JsonFile, TruncatedFile) {
  const std::string msg = ErrorOf([] { ParseJsonText("{\"a\": [1, 2", "cut.json"); });
  EXPECT_THAT(msg, HasSubstr("cut.json"));
  EXPECT_THAT(msg, HasSubstr("invalid JSON"));
}

TEST(JsonFile, MissingFile) {
  EXPECT_THAT(ErrorOf([] { ReadJsonFile("/nonexistent/x.json"); }),
              HasSubstr("/nonexistent/x.json: cannot open"));
}

TEST(JsonCursor, TypeErrorsNameThePointer) {
  const Json j = Json::parse(R"({"a": {"b": [1, "two", 3.5]}, "n": 2.5})");
  const JsonCursor c(j, "f.json");
  EXPECT_EQ(c["a"]["b"].At(0).AsInt(), 1);
  EXPECT_THAT(ErrorOf([&] { c["a"]["b"].At(1).AsDouble(); }),
              HasSubstr("f.json: /a/b/1: expected a number, got string"));
  EXPECT_THAT(ErrorOf([&] { c["a"]["b"].At(2).AsInt(); }), HasSubstr("/a/b/2: expected an integer"));
  EXPECT_THAT(ErrorOf([&] { c["a"]["zz"]; }), HasSubstr("/a: missing required member \"zz\""));
  EXPECT_THAT(ErrorOf([&] { c["a"]["b"].At(7); }), HasSubstr("/a/b: index 7 out of range"));
  EXPECT_THAT(ErrorOf([&] { c["n"].AsString(); }), HasSubstr("/n: expected a string"));
  EXPECT_EQ(c.GetDouble("missing", 4.0), 4.0);
  EXPECT_THAT(ErrorOf([&] { c.GetInt("n", 0); }), HasSubstr("/n: expected an integer"));
}

TEST(JsonCursor, UnknownKeysAreReported) {
  const Json j = Json::parse(R"({"widht": 3})");
  EXPECT_THAT(ErrorOf([&] { JsonCursor(j, "r.json").CheckKnownKeys({"width", "height"}); }),
              HasSubstr("unknown member \"widht\""));
}

TEST(JsonCursor, FixedArrays) {
  const Json j = Json::parse(R"({"p": [1, 2, 3], "q": [1, 2]})");
  const JsonCursor c(j, "f");
  EXPECT_EQ((c["p"].AsFixed<3>()[2]), 3);
  EXPECT_THAT(ErrorOf([&] { c["q"].AsFixed<3>(); }), HasSubstr("/q: expected an array of 3 numbers"));
}

}  // namespace
}  // namespace panopose
