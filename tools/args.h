// The argument parser of the sub-commands (tools/*_command.cpp): options declared with their names
// and the number of values they take, positional arguments, --help/-h, and usage errors:
//
//   CommandArgs args("hydra-fourier compare", kUsage);
//   args.flag({"--json"}, json);
//   args.text({"--heatmap"}, heatmap);
//   args.option({"--block"}, 1, [&](const std::string& flag, const Values& v) {
//     return parseInt(v[0], block) && block >= 1 ? "" : "--block needs a positive integer";
//   });
//   args.positional(a).positional(b);
//   if (auto status = args.parse(argc, argv)) return *status;
//
// Every argument that starts with '-' is an option; the others are positional. A usage error
// prints "PROGRAM: what is wrong" and the usage text on stderr and makes the command exit 2;
// --help and -h print the help text on stdout and exit 0.
#pragma once
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace hf::cli {

class CommandArgs {
 public:
  using Values = std::vector<std::string>;
  // Reads an option's values; returns "" when they are good, else the message of the usage error.
  // `flag` is the option as typed ("--out" for "--out=FILE").
  using Reader = std::function<std::string(const std::string& flag, const Values& values)>;
  // Names an argument in a message ("unknown option '-x'").
  using Message = std::function<std::string(const std::string& arg)>;

  // program: the prefix of messages ("hydra-fourier compare"); usage: printed after a usage error;
  // help: printed for --help/-h (empty: the usage).
  CommandArgs(std::string program, std::string usage, std::string help = "");

  // An option taking `count` values (0: a flag); the reader runs when it is given. A name ending
  // in '=' ("--out=") takes its one value in the same argument ("--out=FILE").
  CommandArgs& option(std::vector<std::string> names, int count, Reader read);
  CommandArgs& flag(std::vector<std::string> names, bool& value);
  CommandArgs& text(std::vector<std::string> names, std::string& value);
  // A positional argument goes into the first declared `value` that is still empty (an option may
  // fill one too: validate's -in FILE).
  CommandArgs& positional(std::string& value);
  // Every positional argument after the declared ones goes into `rest` (without it, one more is a
  // usage error, see extraArgument).
  CommandArgs& positionals(std::vector<std::string>& rest);
  // The message for an option that is not declared; default "unknown or incomplete option 'ARG'".
  CommandArgs& unknownOption(Message m);
  // The message for an option given without all its values; default: the unknown-option message.
  CommandArgs& missingValue(Message m);
  // The message for a positional argument beyond the declared ones; default "unexpected argument 'ARG'".
  CommandArgs& extraArgument(Message m);

  // Parses argv[1..argc-1]. nullopt: go on; otherwise the command's exit status: 0 after --help,
  // 2 after a usage error (printed).
  std::optional<int> parse(int argc, char** argv);
  // Prints "PROGRAM: message" and the usage on stderr; returns 2 (for the checks after parse()).
  int usageError(const std::string& message) const;
  const std::string& usage() const { return usage_; }

 private:
  struct Option {
    std::vector<std::string> names;
    int count = 0;
    Reader read;
    bool inlineValue = false;  // names.front() ends in '=' and the value follows it
  };
  std::string program_, usage_, help_;
  std::vector<Option> options_;
  std::vector<std::string*> positional_;
  std::vector<std::string>* rest_ = nullptr;
  Message unknown_, missing_, extra_;
};

}  // namespace hf::cli
