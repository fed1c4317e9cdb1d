// The render command line's option table (tools/render_options.h) against what the user sees: every
// option of the table is in `hydra-fourier --help` and in the option table of docs/cli.md, in the
// same order, and neither lists an option the table lacks; the executable accepts every spelling.
#include <gtest/gtest.h>

#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "tests/core/cli_util.h"
#include "tools/render_options.h"

using namespace hf::test;
using hf::cli::OptionValue;
using hf::cli::RenderOption;

namespace {

// The table's options as --help and docs/cli.md write them: each label ("-in FILE"), then its
// aliases ("-q"), in table order.
std::vector<std::string> tableLabels() {
  std::vector<std::string> v;
  for (const RenderOption& o : hf::cli::renderOptions()) {
    v.push_back(o.label());
    for (size_t k = 1; k < o.spellings.size(); ++k) v.push_back(o.spellings[k]);
  }
  return v;
}

std::string trim(const std::string& s) {
  size_t a = s.find_first_not_of(' '), b = s.find_last_not_of(' ');
  return a == std::string::npos ? "" : s.substr(a, b - a + 1);
}

// The option lines of --help ("  -in FILE             text"): the labels before the text, in order.
std::vector<std::string> helpLabels(const std::string& help) {
  std::vector<std::string> v;
  std::istringstream in(help);
  std::string line;
  bool inOptions = false;
  while (std::getline(in, line)) {
    if (line.rfind("Render options", 0) == 0) {
      inOptions = true;
      continue;
    }
    if (!inOptions) continue;
    if (line.empty()) break;  // the section ends at the first empty line
    if (line.rfind("  -", 0) != 0) continue;  // a continuation line
    // The text starts in column 23, after at least one space.
    std::string labels = trim(line.substr(2, 21));
    size_t start = 0;
    for (size_t comma; (comma = labels.find(", ", start)) != std::string::npos; start = comma + 2)
      v.push_back(labels.substr(start, comma - start));
    v.push_back(labels.substr(start));
  }
  return v;
}

// The first column of docs/cli.md's option table (under "## Render options"): each code span, in
// order, with "\|" read as "|".
std::vector<std::string> docLabels(const std::string& md) {
  std::vector<std::string> v;
  size_t section = md.find("\n## Render options\n");
  if (section == std::string::npos) return v;
  size_t end = md.find("\n## ", section + 1);
  std::istringstream in(md.substr(section, end == std::string::npos ? std::string::npos : end - section));
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("| `-", 0) != 0) continue;
    // The first cell ends at the first '|' that is not written "\|".
    size_t cellEnd = 1;
    while ((cellEnd = line.find('|', cellEnd)) != std::string::npos && line[cellEnd - 1] == '\\') ++cellEnd;
    std::string cell = line.substr(1, cellEnd == std::string::npos ? std::string::npos : cellEnd - 1);
    for (size_t a = cell.find('`'); a != std::string::npos; a = cell.find('`', a)) {
      size_t b = cell.find('`', a + 1);
      if (b == std::string::npos) break;
      std::string span;
      for (size_t k = a + 1; k < b; ++k)
        if (!(cell[k] == '\\' && cell[k + 1] == '|')) span += cell[k];
      v.push_back(span);
      a = b + 1;
    }
  }
  return v;
}

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) {
    if (!s.empty()) s += " · ";
    s += x;
  }
  return s;
}

// A value each option accepts.
std::string sampleValue(const RenderOption& o) {
  switch (o.value) {
    case OptionValue::None: return "";
    case OptionValue::Text: return "x.xml";
    case OptionValue::Integer: return std::to_string(o.lo);
    case OptionValue::Seconds: return "1.5";
    case OptionValue::Bytes: return "1G";
    case OptionValue::SampleRange: return "0:1";
    case OptionValue::Gamma: return "2.2";
    case OptionValue::Define: return "k=v";
  }
  return "";
}

std::string undashed(const std::string& s) { return s.substr(s.find_first_not_of('-')); }

}  // namespace

TEST(CliOptions, TableSpellingsAreDistinctAndWellFormed) {
  std::set<std::string> names;
  for (const RenderOption& o : hf::cli::renderOptions()) {
    EXPECT_FALSE(o.help.empty()) << o.label();
    EXPECT_EQ(o.metavar.empty(), o.value == OptionValue::None) << o.label() << ": a value needs a placeholder";
    if (o.value == OptionValue::Integer) {
      EXPECT_LT(o.lo, o.hi) << o.label();
    }
    for (const std::string& s : o.spellings) {
      ASSERT_TRUE(s.rfind("-", 0) == 0 && s.size() >= 2) << s;
      EXPECT_TRUE(names.insert(undashed(s)).second) << s << " is in the table twice";
    }
  }
  EXPECT_GE(names.size(), 25u);
}

TEST_F(CliTest, HelpListsTheOptionTable) {
  Result r = run("--help");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(join(helpLabels(r.out)), join(tableLabels())) << r.out;
}

TEST(CliOptions, DocsOptionTableListsTheOptionTable) {
  std::string md = slurp(kSrc + "/docs/cli.md");
  ASSERT_FALSE(md.empty());
  EXPECT_EQ(join(docLabels(md)), join(tableLabels()));
}

TEST(CliOptions, DocLabelsAreReadFromTheFirstColumnOnly) {
  std::string md =
      "\n## Render options\n\n| option | meaning |\n|---|---|\n| `-a N`, `-b` | see `-c` |\n| `-g 1\\|x` | `x` |\n"
      "## Next\n| `-z` | outside |\n";
  EXPECT_EQ(join(docLabels(md)), "-a N · -b · -g 1|x");
}

// Every spelling of every option is accepted: with one dash, with two, as --name=value, with '_' for
// '-'; --help then exits 0 before anything is loaded.
TEST_F(CliTest, EveryTableSpellingIsAccepted) {
  std::vector<std::string> forms = {"one dash", "two dashes", "inline value", "underscore"};
  for (const std::string& form : forms) {
    std::string args;
    for (const RenderOption& o : hf::cli::renderOptions()) {
      for (const std::string& s : o.spellings) {
        std::string name = undashed(s), value = sampleValue(o);
        if (o.value == OptionValue::Define) {
          args += " -D " + value;
          continue;
        }
        if (form == "underscore")
          for (char& c : name)
            if (c == '-') c = '_';
        args += form == "one dash" ? " -" : " --";
        args += name;
        if (!value.empty()) {
          args += form == "inline value" ? "=" : " ";
          args += quote(value);
        }
      }
    }
    Result r = run(args);
    EXPECT_EQ(r.status, 0) << form << ":" << args << "\n" << r.err;
    EXPECT_NE(r.out.find("usage"), std::string::npos) << form;
  }
}
