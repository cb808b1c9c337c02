// Pattern: the regular expressions users choose names with, and the texts the code takes apart.

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "devre/runtime/pattern.h"

namespace devre {
namespace {

TEST(Pattern, MatchesTheWholeTextOnly) {
  const Pattern p("probe/.*");
  EXPECT_TRUE(p.matches("probe/one"));
  EXPECT_FALSE(p.matches("alpha/probe/one"));  // a vehicle's name is not the declared one
  EXPECT_FALSE(p.matches("other/one"));
  EXPECT_EQ(p.expression(), "probe/.*");
}

TEST(Pattern, ABadExpressionIsAnErrorNamingTheOptionAndTheText) {
  try {
    Pattern("probe/(", "--topics");
    FAIL() << "no PatternError thrown";
  } catch (const PatternError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("--topics 'probe/(' is not a regular expression: ", 0), 0u) << e.what();
  }
  try {
    Pattern("[a-");
    FAIL() << "no PatternError thrown";
  } catch (const PatternError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("'[a-' is not a regular expression: ", 0), 0u) << e.what();
  }
}

TEST(Pattern, MatchGivesTheGroupsOfAWholeMatch) {
  const Pattern p("^fastrtps_port([0-9]{1,5})_(el|sl)$");
  const auto m = p.match("fastrtps_port7413_sl");
  ASSERT_TRUE(m.has_value());
  EXPECT_EQ(*m, (std::vector<std::string>{"fastrtps_port7413_sl", "7413", "sl"}));
  EXPECT_FALSE(p.match("fastrtps_port7413_xl").has_value());
  EXPECT_FALSE(p.match("fastrtps_port123456_el").has_value());
}

TEST(Pattern, FindAllGivesAGroupOfEveryMatchInOrder) {
  const Pattern token("<([^<>]+)>");
  EXPECT_EQ(token.find_all("unknown <depth:far> in rule <3>", 1), (std::vector<std::string>{"depth:far", "3"}));
  EXPECT_EQ(token.find_all("unknown <a>", 0), (std::vector<std::string>{"<a>"}));
  EXPECT_TRUE(token.find_all("no tokens", 1).empty());
}

TEST(Pattern, ReplaceAllPutsTheReplacementLiterally) {
  EXPECT_EQ(Pattern("a+").replace_all("baaac a", "$&"), "b$&c $&");
  EXPECT_EQ(Pattern(R"(\s+)").replace_all("one  two\t\tthree", " "), "one two three");
  EXPECT_EQ(Pattern("x*").replace_all("ab", "-"), "-a-b-");  // empty matches, as std::regex_replace
  EXPECT_EQ(Pattern("q").replace_all("abc", "-"), "abc");
}

TEST(Pattern, ACopyOutlivesItsOriginal) {
  std::vector<Pattern> kept;
  {
    const Pattern p("tool/(start|stop)");
    kept.push_back(p);
  }
  EXPECT_TRUE(kept.front().matches("tool/stop"));
  EXPECT_FALSE(kept.front().matches("tool/other"));
}

}  // namespace
}  // namespace devre
