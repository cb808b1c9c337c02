// ConfigNode: typed access, ranges, unknown keys and the one-line error format.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>

#include "devre/runtime/config.h"

namespace devre {
namespace {

ConfigNode parse(const std::string& text) { return ConfigNode::load_string(text, "/cfg/test.yaml"); }

// Runs `f`, which must throw ConfigError, and returns the error.
template <typename F>
ConfigError error_of(F&& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e;
  }
  ADD_FAILURE() << "no ConfigError thrown";
  return ConfigError("", 0, 0, "", "");
}

TEST(ConfigNode, ReadsTypedValues) {
  const ConfigNode c = parse("a: 1.5\nb: 3\nc: true\nd: text\ne: [1, 2, 3]\nf: [x, y]\n");
  EXPECT_DOUBLE_EQ(c.number("a"), 1.5);
  EXPECT_EQ(c.integer("b"), 3);
  EXPECT_TRUE(c.boolean("c"));
  EXPECT_EQ(c.string("d"), "text");
  EXPECT_EQ(c.numbers("e", 3), (std::vector<double>{1, 2, 3}));
  EXPECT_EQ(c.strings("f"), (std::vector<std::string>{"x", "y"}));
  EXPECT_DOUBLE_EQ(c.number_or("missing", 7.0), 7.0);
  EXPECT_EQ(c.choice_or("missing", "local", {"local", "lab"}), "local");
}

TEST(ConfigNode, ErrorNamesFileLineColumnAndKey) {
  const ConfigNode c = parse("outer:\n  inner:\n    rate_hz: -2\n");
  const ConfigError e = error_of([&] { c.child("outer").child("inner").number("rate_hz", Range::positive()); });
  EXPECT_EQ(e.file(), "/cfg/test.yaml");
  EXPECT_EQ(e.line(), 3);
  EXPECT_EQ(e.column(), 14);  // the value's column
  EXPECT_EQ(e.key(), "outer.inner.rate_hz");
  EXPECT_EQ(std::string(e.what()), "/cfg/test.yaml:3:14: outer.inner.rate_hz: out of range: -2 (allowed: > 0)");
}

TEST(ConfigNode, RejectsUnknownKeysListingTheAllowedOnes) {
  const ConfigNode c = parse("rate_hz: 1\nrat_hz: 2\n");
  const ConfigError e = error_of([&] { c.allow_keys({"rate_hz", "expect"}); });
  EXPECT_EQ(e.line(), 2);
  EXPECT_EQ(e.key(), "rat_hz");
  EXPECT_NE(std::string(e.what()).find("allowed: rate_hz, expect"), std::string::npos);
}

TEST(ConfigNode, ReservedKeysAreAllowed) {
  const ConfigNode c = parse("kind: clock\nrate_hz: 1\n").reserve({"kind"});
  EXPECT_NO_THROW(c.allow_keys({"rate_hz"}));
}

TEST(ConfigNode, RejectsDuplicateKeys) {
  const ConfigNode c = parse("a: 1\nb: 2\na: 3\n");
  const ConfigError e = error_of([&] { c.allow_keys({"a", "b"}); });
  EXPECT_EQ(e.line(), 3);
  EXPECT_NE(std::string(e.what()).find("duplicate key"), std::string::npos);
}

TEST(ConfigNode, RejectsNonFiniteAndNonNumbers) {
  const ConfigNode c = parse("a: .nan\nb: .inf\nc: fast\nd: 2.5\n");
  EXPECT_EQ(error_of([&] { c.number("a"); }).key(), "a");
  EXPECT_EQ(error_of([&] { c.number("b"); }).line(), 2);
  EXPECT_NE(std::string(error_of([&] { c.number("c"); }).what()).find("expected a number, got 'fast'"),
            std::string::npos);
  EXPECT_NE(std::string(error_of([&] { c.integer("d"); }).what()).find("expected an integer"), std::string::npos);
}

TEST(ConfigNode, MissingKeyPointsAtTheMapsKey) {
  const ConfigNode c = parse("# comment\nsection:\n  a: 1\n");
  const ConfigError e = error_of([&] { c.child("section").number("b"); });
  EXPECT_EQ(e.line(), 2);
  EXPECT_EQ(e.key(), "section.b");
  EXPECT_NE(std::string(e.what()).find("missing required key"), std::string::npos);
}

TEST(ConfigNode, ChoiceListsAllowedValues) {
  const ConfigNode c = parse("mode: fast\n");
  const std::string what = error_of([&] { c.choice("mode", {"real", "virtual"}); }).what();
  EXPECT_NE(what.find("'fast' is not allowed (allowed: real, virtual)"), std::string::npos);
}

TEST(ConfigNode, EntryFindsTheNamedOneOrListsTheTable) {
  const std::map<std::string, int> table{{"goto", 1}, {"hover", 2}};
  const ConfigNode c = parse("first: hover\nsecond:\n  kind: glide\n");
  EXPECT_EQ(c.entry("first", table, "task kind")->second, 2);
  const ConfigError e = error_of([&] { c.child("second").entry("kind", table, "task kind"); });
  EXPECT_EQ(e.line(), 3);
  EXPECT_EQ(e.key(), "second.kind");
  EXPECT_NE(std::string(e.what()).find("unknown task kind 'glide' (allowed: goto, hover)"), std::string::npos) << e.what();
}

TEST(ConfigNode, ListSizeIsChecked) {
  const ConfigNode c = parse("v: [1, 2]\n");
  EXPECT_NE(std::string(error_of([&] { c.numbers("v", 3); }).what()).find("expected 3 numbers, got 2"),
            std::string::npos);
}

TEST(ConfigNode, FilesResolveRelativeToTheIncludingFile) {
  const auto dir = std::filesystem::temp_directory_path() / "devre-config-test";
  std::filesystem::create_directories(dir / "sub");
  std::ofstream(dir / "sub" / "inner.yaml") << "value: 42\n";
  std::ofstream(dir / "outer.yaml") << "inner: sub/inner.yaml\nmissing: sub/nothing.yaml\n";
  const ConfigNode outer = ConfigNode::load_file(dir / "outer.yaml");
  EXPECT_EQ(outer.include("inner").integer("value"), 42);
  const ConfigError e = error_of([&] { outer.include("missing"); });
  EXPECT_EQ(e.line(), 2);
  EXPECT_EQ(e.key(), "missing");
  EXPECT_NE(std::string(e.what()).find("file not found"), std::string::npos);
  std::filesystem::remove_all(dir);
}

TEST(ConfigNode, SyntaxErrorsCarryThePosition) {
  const ConfigError e = error_of([] { ConfigNode::load_string("a: [1, 2\nb: 3\n", "/cfg/x.yaml"); });
  EXPECT_EQ(e.file(), "/cfg/x.yaml");
  EXPECT_EQ(e.key(), "yaml");
  EXPECT_GE(e.line(), 1);
}

TEST(ConfigNode, MissingFileIsAnError) {
  const ConfigError e = error_of([] { ConfigNode::load_file("/nonexistent/devre.yaml"); });
  EXPECT_EQ(e.file(), "/nonexistent/devre.yaml");
  EXPECT_NE(std::string(e.what()).find("cannot open file"), std::string::npos);
}

}  // namespace
}  // namespace devre
