// Errors with a source location. Every user-facing problem (bad scene, bad parameter, missing file)
// is reported as "file:line: what is wrong" and the program exits non-zero without writing output.
#pragma once
#include <stdexcept>
#include <algorithm>
#include <string>
#include <vector>

namespace hf {

struct SourceLoc {
  std::string file;  // path as the user gave it (or resolved)
  int line = 0;      // 1-based; 0 = unknown
  std::string str() const { return line > 0 ? file + ":" + std::to_string(line) : file; }
};

// The message is kept on one printable line whatever the input: control characters (a newline in
// a file name, ...) and bytes that are not UTF-8 (a Latin-1 file name) are written as \xNN, and a
// message longer than 4000 bytes (a huge token quoted from a damaged file) is cut.
std::string printableMessage(const std::string& msg);

// A message of several lines that the program composed itself (an itemised estimate, a list of
// advice): each line is made printable on its own, as printableMessage does, and the lines are joined
// with real newlines. Text quoted from an input file stays inside its line.
std::string printableLines(const std::string& msg);

class Error : public std::runtime_error {
 public:
  struct Lines {};  // tag: keep the message's own line breaks (printableLines)
  explicit Error(const std::string& msg) : std::runtime_error(printableMessage(msg)) {}
  explicit Error(const char* msg) : Error(std::string(msg)) {}
  Error(const std::string& msg, Lines) : std::runtime_error(printableLines(msg)) {}
};

inline std::string printableMessage(const std::string& msg) {
  std::string out;
  out.reserve(msg.size());
  auto hex = [&](unsigned char c) {
    static const char* d = "0123456789abcdef";
    out += "\\x";
    out += d[c >> 4];
    out += d[c & 15];
  };
  constexpr size_t kMax = 4000;
  const size_t n = msg.size();
  for (size_t i = 0; i < n;) {
    if (out.size() >= kMax) {
      out += "... (" + std::to_string(n - i) + " more bytes)";
      break;
    }
    const unsigned char c = static_cast<unsigned char>(msg[i]);
    if (c < 0x80) {
      if (c < 0x20 || c == 0x7f) hex(c);
      else out += char(c);
      ++i;
      continue;
    }
    // A well-formed UTF-8 sequence (no overlongs, no surrogates, <= U+10FFFF) is kept as is.
    size_t len = c >= 0xc2 && c <= 0xdf ? 2 : c >= 0xe0 && c <= 0xef ? 3 : c >= 0xf0 && c <= 0xf4 ? 4 : 0;
    bool ok = len > 0 && i + len <= n;
    for (size_t k = 1; ok && k < len; ++k) ok = (static_cast<unsigned char>(msg[i + k]) & 0xc0) == 0x80;
    if (ok && len >= 3) {
      const unsigned char c1 = static_cast<unsigned char>(msg[i + 1]);
      if (c == 0xe0 && c1 < 0xa0) ok = false;  // overlong
      if (c == 0xed && c1 >= 0xa0) ok = false;  // surrogate
      if (c == 0xf0 && c1 < 0x90) ok = false;  // overlong
      if (c == 0xf4 && c1 >= 0x90) ok = false;  // > U+10FFFF
    }
    if (ok) {
      out.append(msg, i, len);
      i += len;
    } else {
      hex(c);
      ++i;
    }
  }
  return out;
}

[[noreturn]] inline void fail(const SourceLoc& loc, const std::string& msg) {
  throw Error(loc.file.empty() ? msg : loc.str() + ": " + msg);
}
[[noreturn]] inline void fail(const std::string& msg) { throw Error(msg); }
// An error whose message has several lines of the program's own (printableLines).
[[noreturn]] inline void failLines(const std::string& msg) { throw Error(msg, Error::Lines{}); }

inline std::string printableLines(const std::string& msg) {
  std::string out;
  size_t start = 0;
  while (true) {
    const size_t nl = msg.find('\n', start);
    out += printableMessage(msg.substr(start, nl == std::string::npos ? std::string::npos : nl - start));
    if (nl == std::string::npos) break;
    out += '\n';
    start = nl + 1;
  }
  return out;
}

// The name of `names` closest to `word` by edit distance (insertions, deletions, substitutions and
// swaps of neighbours, case-insensitive), when it is close enough to be a likely typo: at most 1
// edit for words up to 4 letters, 2 up to 8, 3 beyond. Empty when none is.
template <class Container>
std::string nearestName(const std::string& word, const Container& names) {
  auto lower = [](std::string s) {
    for (char& c : s) c = char(c >= 'A' && c <= 'Z' ? c - 'A' + 'a' : c);
    return s;
  };
  const std::string w = lower(word);
  auto distance = [](const std::string& a, const std::string& b) {
    const size_t n = a.size(), m = b.size();
    std::vector<std::vector<size_t>> d(n + 1, std::vector<size_t>(m + 1));
    for (size_t i = 0; i <= n; ++i) d[i][0] = i;
    for (size_t j = 0; j <= m; ++j) d[0][j] = j;
    for (size_t i = 1; i <= n; ++i)
      for (size_t j = 1; j <= m; ++j) {
        d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + (a[i - 1] != b[j - 1])});
        if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
      }
    return d[n][m];
  };
  const size_t limit = w.size() <= 4 ? 1 : w.size() <= 8 ? 2 : 3;
  std::string best;
  size_t bestD = limit + 1;
  for (const auto& name : names) {
    const size_t dd = distance(w, lower(std::string(name)));
    if (dd < bestD) bestD = dd, best = std::string(name);
  }
  return bestD <= limit ? best : std::string();
}

// Joins names for "valid choices are: a, b, c" messages.
template <class Container>
std::string joinNames(const Container& names) {
  std::string s;
  for (const auto& n : names) {
    if (!s.empty()) s += ", ";
    s += n;
  }
  return s;
}

}  // namespace hf
