// Spectrum file readers (.spd and .csv). See spectrum_files.h.
#include "scene_io/hydra/spectrum_files.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "hydra_core/base/error.h"

namespace hf {

namespace {

std::string trim(const std::string& s) {
  size_t b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return {};
  size_t e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}

// Parses one number (decimal, optional sign, exponent). Fails with file:line on anything else,
// and on NaN/Inf.
float parseNumber(const std::string& tokIn, const SourceLoc& loc, const char* what) {
  std::string tok = trim(tokIn);
  if (tok.size() > 64) fail(loc, std::string(what) + " '" + tok.substr(0, 40) + "...' (" + std::to_string(tok.size()) +
                                     " characters) is not a number");
  if (tok.empty()) fail(loc, std::string("empty ") + what);
  const char* b = tok.data();
  const char* e = tok.data() + tok.size();
  if (*b == '+') ++b;
  double v = 0;
  auto r = std::from_chars(b, e, v, std::chars_format::general);
  if (r.ec == std::errc::result_out_of_range)
    fail(loc, std::string(what) + " '" + tok + "' is out of range");
  if (r.ec != std::errc() || r.ptr != e) fail(loc, std::string(what) + " '" + tok + "' is not a number");
  if (!std::isfinite(v) || std::fabs(v) > 3.0e38) fail(loc, std::string(what) + " '" + tok + "' is not finite");
  return float(v);
}

std::string readText(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) fail(path + ": is a folder, not a spectrum file");
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path + ": cannot open spectrum file");
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) fail(path + ": cannot read spectrum file");
  return ss.str();
}

std::vector<std::string> splitLines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    lines.push_back(line);
  }
  return lines;
}

// Shared validation of parsed samples with the line of each sample for messages.
TabulatedSpectrum finish(const std::string& path, std::vector<float> lam, std::vector<float> val,
                         const std::vector<int>& lineOf, int lastLine, const std::string& name) {
  if (lam.empty()) fail(SourceLoc{path, lastLine > 0 ? lastLine : 1}, "spectrum file has no samples");
  for (size_t i = 1; i < lam.size(); ++i) {
    if (lam[i] == lam[i - 1])
      fail(SourceLoc{path, lineOf[i]}, "duplicate wavelength " + std::to_string(lam[i]) + " nm (also on line " +
                                           std::to_string(lineOf[i - 1]) + ")");
    if (lam[i] < lam[i - 1])
      fail(SourceLoc{path, lineOf[i]}, "wavelengths must be ascending: " + std::to_string(lam[i]) +
                                           " nm after " + std::to_string(lam[i - 1]) + " nm");
  }
  TabulatedSpectrum s(std::move(lam), std::move(val), SourceLoc{path, 0});
  s.name = name;
  return s;
}

// Splits one CSV line: commas separate, double quotes quote ("" inside quotes is a quote).
std::vector<std::string> splitCsv(const std::string& line, const SourceLoc& loc) {
  std::vector<std::string> cells;
  std::string cur;
  bool quoted = false, wasQuoted = false;
  for (size_t i = 0; i < line.size(); ++i) {
    char c = line[i];
    if (quoted) {
      if (c == '"') {
        if (i + 1 < line.size() && line[i + 1] == '"') {
          cur += '"';
          ++i;
        } else {
          quoted = false;
        }
      } else {
        cur += c;
      }
    } else if (c == '"') {
      if (!trim(cur).empty()) fail(loc, "misplaced quote in CSV cell");
      cur.clear();
      quoted = wasQuoted = true;
    } else if (c == ',') {
      cells.push_back(wasQuoted ? cur : trim(cur));
      cur.clear();
      wasQuoted = false;
    } else {
      cur += c;
    }
  }
  if (quoted) fail(loc, "unterminated quote in CSV line");
  cells.push_back(wasQuoted ? cur : trim(cur));
  return cells;
}

std::string baseName(const std::string& path) {
  size_t s = path.find_last_of("/\\");
  return s == std::string::npos ? path : path.substr(s + 1);
}

bool endsWithCi(const std::string& s, const std::string& suffix) {
  if (s.size() < suffix.size()) return false;
  for (size_t i = 0; i < suffix.size(); ++i)
    if (std::tolower((unsigned char)s[s.size() - suffix.size() + i]) != std::tolower((unsigned char)suffix[i]))
      return false;
  return true;
}

}  // namespace

// .spd: one "lambda value" pair per line (whitespace or a comma between), '#' starts a comment
// (whole line or trailing), blank lines ignored, CRLF accepted.
TabulatedSpectrum loadSpd(const std::string& path) { return parseSpd(readText(path), path); }

TabulatedSpectrum parseSpd(const std::string& text, const std::string& path) {
  std::vector<std::string> lines = splitLines(text);
  std::vector<float> lam, val;
  std::vector<int> lineOf;
  for (size_t li = 0; li < lines.size(); ++li) {
    SourceLoc loc{path, int(li) + 1};
    std::string l = lines[li];
    size_t hash = l.find('#');
    if (hash != std::string::npos) l.resize(hash);
    for (char& c : l)
      if (c == ',' || c == '\t' || c == ';') c = ' ';
    std::istringstream ss(l);
    std::vector<std::string> tok;
    std::string t;
    while (ss >> t) tok.push_back(t);
    if (tok.empty()) continue;
    if (tok.size() != 2)
      fail(loc, "expected 'wavelength value', found " + std::to_string(tok.size()) + " fields");
    lam.push_back(parseNumber(tok[0], loc, "wavelength"));
    val.push_back(parseNumber(tok[1], loc, "value"));
    lineOf.push_back(int(li) + 1);
  }
  return finish(path, std::move(lam), std::move(val), lineOf, int(lines.size()), baseName(path));
}

// CSV: the first non-empty, non-'#' line is the header; column 0 is the wavelength in nm. The
// value column is chosen by its header name (exact, after trimming; quoted names allowed), or the
// first value column (column 1) when 'column' is empty.
TabulatedSpectrum loadCsvSpectrum(const std::string& path, const std::string& column) {
  return parseCsvSpectrum(readText(path), path, column);
}

TabulatedSpectrum parseCsvSpectrum(const std::string& text, const std::string& path, const std::string& column) {
  std::vector<std::string> lines = splitLines(text);
  size_t li = 0;
  auto skippable = [](const std::string& l) {
    std::string t = trim(l);
    return t.empty() || t[0] == '#';
  };
  while (li < lines.size() && skippable(lines[li])) ++li;
  if (li == lines.size()) fail(SourceLoc{path, std::max(1, int(lines.size()))}, "CSV file is empty (no header row)");
  SourceLoc headerLoc{path, int(li) + 1};
  std::vector<std::string> header = splitCsv(lines[li], headerLoc);
  if (header.size() < 2) fail(headerLoc, "CSV header needs a wavelength column and at least one value column");
  size_t col = 1;
  if (!column.empty()) {
    std::string want = trim(column);
    auto it = std::find(header.begin() + 1, header.end(), want);
    if (it == header.end())
      fail(headerLoc, "no column '" + want + "'; valid choices are: " +
                          joinNames(std::vector<std::string>(header.begin() + 1, header.end())));
    col = size_t(it - header.begin());
  }
  std::vector<float> lam, val;
  std::vector<int> lineOf;
  for (++li; li < lines.size(); ++li) {
    if (skippable(lines[li])) continue;
    SourceLoc loc{path, int(li) + 1};
    std::vector<std::string> cells = splitCsv(lines[li], loc);
    if (cells.size() != header.size())
      fail(loc, "row has " + std::to_string(cells.size()) + " columns, the header has " + std::to_string(header.size()));
    lam.push_back(parseNumber(cells[0], loc, "wavelength"));
    val.push_back(parseNumber(cells[col], loc, ("value in column '" + header[col] + "'").c_str()));
    lineOf.push_back(int(li) + 1);
  }
  return finish(path, std::move(lam), std::move(val), lineOf, int(lines.size()), baseName(path) + ":" + header[col]);
}

// "x.spd", "x.csv" or "x.csv:column" (the column may contain anything after the first ".csv:").
TabulatedSpectrum loadSpectrumFile(const std::string& pathAndColumn) {
  std::string lower = pathAndColumn;
  for (char& c : lower) c = char(std::tolower((unsigned char)c));
  size_t p = lower.find(".csv:");
  if (p != std::string::npos)
    return loadCsvSpectrum(pathAndColumn.substr(0, p + 4), pathAndColumn.substr(p + 5));
  if (endsWithCi(pathAndColumn, ".csv")) return loadCsvSpectrum(pathAndColumn, "");
  if (endsWithCi(pathAndColumn, ".spd") || endsWithCi(pathAndColumn, ".txt") || endsWithCi(pathAndColumn, ".dat"))
    return loadSpd(pathAndColumn);
  fail(pathAndColumn + ": unknown spectrum file type (expected .spd or .csv[:column])");
}

}  // namespace hf
