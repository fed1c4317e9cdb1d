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
// --help and -h print the help text on stdout and exit 0. Header-only (tests/core/test_cli_args.cpp
// tests it without the commands' library).
#pragma once
#include <algorithm>
#include <cstdio>
#include <functional>
#include <optional>
#include <string>
#include <utility>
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

// ------------------------------------------------------------------------------------------------

inline CommandArgs::CommandArgs(std::string program, std::string usage, std::string help)
    : program_(std::move(program)), usage_(std::move(usage)), help_(std::move(help)) {
  unknown_ = [](const std::string& a) { return "unknown or incomplete option '" + a + "'"; };
  extra_ = [](const std::string& a) { return "unexpected argument '" + a + "'"; };
}

inline CommandArgs& CommandArgs::option(std::vector<std::string> names, int count, Reader read) {
  // "--out=" (a name ending in '='): one more option, the value written after the '='.
  std::vector<std::string> plain;
  for (std::string& n : names) {
    if (!n.empty() && n.back() == '=' && count == 1) options_.push_back({{n}, 1, read, true});
    else plain.push_back(std::move(n));
  }
  options_.push_back({std::move(plain), count, std::move(read), false});
  return *this;
}

inline CommandArgs& CommandArgs::flag(std::vector<std::string> names, bool& value) {
  return option(std::move(names), 0, [&value](const std::string&, const Values&) {
    value = true;
    return std::string();
  });
}

inline CommandArgs& CommandArgs::text(std::vector<std::string> names, std::string& value) {
  return option(std::move(names), 1, [&value](const std::string&, const Values& v) {
    value = v[0];
    return std::string();
  });
}

inline CommandArgs& CommandArgs::positional(std::string& value) {
  positional_.push_back(&value);
  return *this;
}

inline CommandArgs& CommandArgs::positionals(std::vector<std::string>& rest) {
  rest_ = &rest;
  return *this;
}

inline CommandArgs& CommandArgs::unknownOption(Message m) {
  unknown_ = std::move(m);
  return *this;
}

inline CommandArgs& CommandArgs::missingValue(Message m) {
  missing_ = std::move(m);
  return *this;
}

inline CommandArgs& CommandArgs::extraArgument(Message m) {
  extra_ = std::move(m);
  return *this;
}

inline int CommandArgs::usageError(const std::string& message) const {
  std::fprintf(stderr, "%s: %s\n%s", program_.c_str(), message.c_str(), usage_.c_str());
  return 2;
}

inline std::optional<int> CommandArgs::parse(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a.empty() || a[0] != '-') {
      auto free = std::find_if(positional_.begin(), positional_.end(), [](const std::string* p) { return p->empty(); });
      if (free != positional_.end()) **free = a;
      else if (rest_) rest_->push_back(a);
      else return usageError(extra_(a));
      continue;
    }
    auto it = std::find_if(options_.begin(), options_.end(), [&](const Option& o) {
      return std::find(o.names.begin(), o.names.end(), a) != o.names.end();
    });
    if (it == options_.end())  // "--out=FILE"
      it = std::find_if(options_.begin(), options_.end(), [&](const Option& o) {
        return o.inlineValue && a.rfind(o.names.front(), 0) == 0;
      });
    if (it == options_.end()) {
      if (a == "--help" || a == "-h") {
        std::fputs((help_.empty() ? usage_ : help_).c_str(), stdout);
        return 0;
      }
      return usageError(unknown_(a));
    }
    Values values;
    std::string flag = a;
    if (it->inlineValue) {
      values.push_back(a.substr(a.find('=') + 1));
      flag = a.substr(0, a.find('='));
    } else {
      if (i + it->count >= argc) return usageError(missing_ ? missing_(a) : unknown_(a));
      values.assign(argv + i + 1, argv + i + 1 + it->count);
      i += it->count;
    }
    if (std::string message = it->read(flag, values); !message.empty()) return usageError(message);
  }
  return std::nullopt;
}

}  // namespace hf::cli
