#include "tools/args.h"

#include <algorithm>
#include <cstdio>
#include <utility>

namespace hf::cli {

CommandArgs::CommandArgs(std::string program, std::string usage, std::string help)
    : program_(std::move(program)), usage_(std::move(usage)), help_(std::move(help)) {
  unknown_ = [](const std::string& a) { return "unknown or incomplete option '" + a + "'"; };
  extra_ = [](const std::string& a) { return "unexpected argument '" + a + "'"; };
}

CommandArgs& CommandArgs::option(std::vector<std::string> names, int count, Reader read) {
  // "--out=" (a name ending in '='): one more option, the value written after the '='.
  std::vector<std::string> plain;
  for (std::string& n : names) {
    if (!n.empty() && n.back() == '=' && count == 1) options_.push_back({{n}, 1, read, true});
    else plain.push_back(std::move(n));
  }
  options_.push_back({std::move(plain), count, std::move(read), false});
  return *this;
}

CommandArgs& CommandArgs::flag(std::vector<std::string> names, bool& value) {
  return option(std::move(names), 0, [&value](const std::string&, const Values&) {
    value = true;
    return std::string();
  });
}

CommandArgs& CommandArgs::text(std::vector<std::string> names, std::string& value) {
  return option(std::move(names), 1, [&value](const std::string&, const Values& v) {
    value = v[0];
    return std::string();
  });
}

CommandArgs& CommandArgs::positional(std::string& value) {
  positional_.push_back(&value);
  return *this;
}

CommandArgs& CommandArgs::positionals(std::vector<std::string>& rest) {
  rest_ = &rest;
  return *this;
}

CommandArgs& CommandArgs::unknownOption(Message m) {
  unknown_ = std::move(m);
  return *this;
}

CommandArgs& CommandArgs::missingValue(Message m) {
  missing_ = std::move(m);
  return *this;
}

CommandArgs& CommandArgs::extraArgument(Message m) {
  extra_ = std::move(m);
  return *this;
}

int CommandArgs::usageError(const std::string& message) const {
  std::fprintf(stderr, "%s: %s\n%s", program_.c_str(), message.c_str(), usage_.c_str());
  return 2;
}

std::optional<int> CommandArgs::parse(int argc, char** argv) {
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
