// The sub-commands' argument parser (tools/args.h): options with values, flags, positional
// arguments, --help, and usage errors (the message and the usage on stderr, exit status 2).
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "tools/args.h"

using hf::cli::CommandArgs;

namespace {

struct Parsed {
  std::optional<int> status;
  std::string out, err;
};

Parsed parse(CommandArgs& args, std::vector<std::string> words) {
  words.insert(words.begin(), "cmd");
  std::vector<char*> argv;
  for (std::string& w : words) argv.push_back(w.data());
  testing::internal::CaptureStdout();
  testing::internal::CaptureStderr();
  Parsed p;
  p.status = args.parse(int(argv.size()), argv.data());
  p.out = testing::internal::GetCapturedStdout();
  p.err = testing::internal::GetCapturedStderr();
  return p;
}

// A command with a flag, a text option (also --out=FILE), a checked two-value option and two
// positional arguments.
struct Example {
  bool json = false;
  std::string out, a, b;
  int lo = 0, hi = 0;
  CommandArgs args{"hydra-fourier example", "usage: hydra-fourier example A B [--json] [-out F] [--range LO HI]\n",
                   "usage: ...\nthe long help\n"};
  Example() {
    args.flag({"--json"}, json)
        .text({"-out", "--out", "--out="}, out)
        .option({"--range"}, 2,
                [this](const std::string& flag, const CommandArgs::Values& v) {
                  lo = std::stoi(v[0]);
                  hi = std::stoi(v[1]);
                  return lo < hi ? std::string() : flag + " needs LO < HI";
                })
        .positional(a)
        .positional(b);
  }
};

}  // namespace

TEST(CommandArgs, ReadsOptionsAndPositionalArgumentsInAnyOrder) {
  Example e;
  Parsed p = parse(e.args, {"x.exr", "--json", "--range", "2", "5", "y.exr", "--out=o.png"});
  EXPECT_FALSE(p.status.has_value()) << p.err;
  EXPECT_TRUE(e.json);
  EXPECT_EQ(e.a, "x.exr");
  EXPECT_EQ(e.b, "y.exr");
  EXPECT_EQ(e.lo, 2);
  EXPECT_EQ(e.hi, 5);
  EXPECT_EQ(e.out, "o.png");
  EXPECT_EQ(p.err, "");
  Example f;
  EXPECT_FALSE(parse(f.args, {"-out", "p.exr"}).status.has_value());
  EXPECT_EQ(f.out, "p.exr");
  EXPECT_EQ(f.a, "");
}

TEST(CommandArgs, HelpPrintsTheHelpOnStdoutAndExitsZero) {
  for (const char* h : {"--help", "-h"}) {
    Example e;
    Parsed p = parse(e.args, {"x.exr", h, "--bogus"});
    ASSERT_TRUE(p.status.has_value()) << h;
    EXPECT_EQ(*p.status, 0) << h;
    EXPECT_EQ(p.out, "usage: ...\nthe long help\n") << h;
    EXPECT_EQ(p.err, "") << h;
  }
}

TEST(CommandArgs, UsageErrorsPrintTheMessageAndTheUsageAndExitTwo) {
  struct Case {
    std::vector<std::string> words;
    std::string message;
  };
  const std::vector<Case> cases = {
      {{"--bogus"}, "unknown or incomplete option '--bogus'"},
      {{"a", "--range", "1"}, "unknown or incomplete option '--range'"},  // a value is missing
      {{"--range", "5", "2"}, "--range needs LO < HI"},
      {{"a", "b", "c"}, "unexpected argument 'c'"},
      {{"-out"}, "unknown or incomplete option '-out'"},
  };
  for (const Case& c : cases) {
    Example e;
    Parsed p = parse(e.args, c.words);
    ASSERT_TRUE(p.status.has_value()) << c.message;
    EXPECT_EQ(*p.status, 2) << c.message;
    EXPECT_EQ(p.err, "hydra-fourier example: " + c.message + "\n" + e.args.usage());
    EXPECT_EQ(p.out, "");
  }
}

TEST(CommandArgs, MessagesAndTheRestOfThePositionalArgumentsCanBeChosen) {
  std::vector<std::string> rest;
  std::string first;
  CommandArgs args("merge", "usage: merge A B ...\n");
  args.positional(first)
      .positionals(rest)
      .unknownOption([](const std::string& a) { return "unknown option '" + a + "'"; })
      .missingValue([](const std::string& a) { return a + " needs a value"; });
  std::string out;
  args.text({"-out"}, out);
  Parsed p = parse(args, {"a", "b", "c"});
  EXPECT_FALSE(p.status.has_value());
  EXPECT_EQ(first, "a");
  EXPECT_EQ(rest, (std::vector<std::string>{"b", "c"}));
  EXPECT_EQ(parse(args, {"-x"}).err, "merge: unknown option '-x'\nusage: merge A B ...\n");
  EXPECT_EQ(parse(args, {"-out"}).err, "merge: -out needs a value\nusage: merge A B ...\n");
  EXPECT_EQ(args.usageError("two images are needed"), 2);
}
