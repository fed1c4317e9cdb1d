// Tabulated spectra and their file readers (.spd and .csv). See spectrum.h.
#include "spectrum.h"
#include "math.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace hf {

TabulatedSpectrum::TabulatedSpectrum(std::vector<float> lambda, std::vector<float> value, const SourceLoc& loc)
    : lambda_(std::move(lambda)), value_(std::move(value)) {
  if (lambda_.size() != value_.size())
    fail(loc, "spectrum has " + std::to_string(lambda_.size()) + " wavelengths but " +
                  std::to_string(value_.size()) + " values");
  if (lambda_.empty()) fail(loc, "spectrum has no samples");
  for (size_t i = 0; i < lambda_.size(); ++i) {
    if (!std::isfinite(lambda_[i]) || !std::isfinite(value_[i]))
      fail(loc, "spectrum sample " + std::to_string(i) + " is not finite (NaN or Inf)");
    if (i > 0 && !(lambda_[i] > lambda_[i - 1]))
      fail(loc, "spectrum wavelengths must be strictly ascending (" + std::to_string(lambda_[i - 1]) +
                    " then " + std::to_string(lambda_[i]) + " nm)");
  }
  buildBuckets();
}

void TabulatedSpectrum::buildBuckets() {
  bucket_.clear();
  grid_.clear();
  uniform_ = false;
  uniformValues_.clear();
  if (lambda_.size() >= 2) {
    double d0 = double(lambda_[1]) - lambda_[0];
    bool uni = d0 > 0;
    for (size_t i = 1; uni && i < lambda_.size(); ++i) {
      double expect = double(lambda_[0]) + d0 * double(i);
      uni = std::abs(double(lambda_[i]) - expect) <= 1e-5 * std::max(1.0, std::abs(expect));
    }
    bool integral = !uni && double(lambda_.back()) - lambda_.front() <= 20000;
    for (size_t i = 0; integral && i < lambda_.size(); ++i) integral = lambda_[i] == std::round(lambda_[i]);
    if (uni) {
      uniform_ = true;
      step_ = float((double(lambda_.back()) - lambda_[0]) / double(lambda_.size() - 1));
      invStep_ = 1.0f / step_;
      uniformValues_ = value_;
    } else if (integral) {
      uniform_ = true;
      step_ = invStep_ = 1.0f;
      size_t count = size_t(lambda_.back() - lambda_.front()) + 1;
      uniformValues_.resize(count);
      size_t seg = 0;
      for (size_t j = 0; j < count; ++j) {
        float x = lambda_.front() + float(j);
        while (seg + 2 < lambda_.size() && lambda_[seg + 1] <= x) ++seg;
        float t = (x - lambda_[seg]) / (lambda_[seg + 1] - lambda_[seg]);
        uniformValues_[j] = value_[seg] + t * (value_[seg + 1] - value_[seg]);
      }
    }
  }
  double span = double(lambda_.back()) - double(lambda_.front());
  if (lambda_.size() < 2 || !(span > 0) || span > 1e6) return;  // binary search fallback
  slope_.resize(lambda_.size() - 1);
  for (size_t i = 0; i + 1 < lambda_.size(); ++i)
    slope_[i] = (value_[i + 1] - value_[i]) / (lambda_[i + 1] - lambda_[i]);
  size_t nb = size_t(std::ceil(span)) + 1;
  bucket_.resize(nb);
  size_t i = 0;
  for (size_t b = 0; b < nb; ++b) {
    float edge = float(double(lambda_.front()) + double(b));
    while (i < lambda_.size() && !(lambda_[i] > edge)) ++i;
    bucket_[b] = uint32_t(i);
  }
  bool integral = true;
  for (float l : lambda_) integral = integral && l == std::round(l);
  if (integral) {
    grid_.resize(471);
    for (int j = 0; j < 471; ++j) grid_[j] = eval(kLambdaMin + float(j));
  }
}

// Piecewise-linear; the outermost value is held outside [lambda.front(), lambda.back()].
float TabulatedSpectrum::eval(float lambda) const {
  const size_t n = lambda_.size();
  if (n == 0) return 0.0f;
  if (!(lambda > lambda_.front())) return value_.front();  // also catches NaN input
  if (lambda >= lambda_.back()) return value_.back();
  // First sample strictly greater than lambda; i >= 1 and i <= n-1 here.
  size_t i;
  if (!bucket_.empty()) {
    // one bucket back: float rounding of (lambda - front) may land on the next integer
    size_t b = std::min(bucket_.size() - 1, size_t(lambda - lambda_.front()));
    i = std::max<size_t>(1, bucket_[b > 0 ? b - 1 : 0]);
    while (i < n - 1 && !(lambda_[i] > lambda)) ++i;
  } else {
    i = size_t(std::upper_bound(lambda_.begin(), lambda_.end(), lambda) - lambda_.begin());
  }
  if (!slope_.empty()) return value_[i - 1] + (lambda - lambda_[i - 1]) * slope_[i - 1];
  float l0 = lambda_[i - 1], l1 = lambda_[i];
  float t = (lambda - l0) / (l1 - l0);
  return lerp(t, value_[i - 1], value_[i]);
}

void TabulatedSpectrum::evalMany(const float* lambda, int n, float* out) const {
  if (!uniform_) {
    if (bucket_.empty()) {
      for (int i = 0; i < n; ++i) out[i] = eval(lambda[i]);
      return;
    }
    // Same result as eval(): bucket start, short forward walk, slope form of the lerp.
    const float* L = lambda_.data();
    const float* V = value_.data();
    const float* S = slope_.data();
    const float lo = L[0], hi = lambda_.back();
    const size_t last = lambda_.size() - 1, nb = bucket_.size();
    for (int j = 0; j < n; ++j) {
      float x = lambda[j];
      if (!(x > lo)) {
        out[j] = V[0];
        continue;
      }
      if (x >= hi) {
        out[j] = V[last];
        continue;
      }
      size_t b = std::min(nb - 1, size_t(x - lo));
      size_t i = std::max<size_t>(1, bucket_[b > 0 ? b - 1 : 0]);
      while (i < last && !(L[i] > x)) ++i;
      out[j] = V[i - 1] + (x - L[i - 1]) * S[i - 1];
    }
    return;
  }
  const float l0 = lambda_.front();
  const int last = int(uniformValues_.size()) - 1;
  const float* v = uniformValues_.data();
  for (int i = 0; i < n; ++i) {
    float t = (lambda[i] - l0) * invStep_;
    t = t > 0 ? (t < float(last) ? t : float(last)) : 0.0f;  // hold the outermost values (NaN -> 0)
    int k = std::min(int(t), last - 1);
    float f = t - float(k);
    out[i] = v[k] + f * (v[k + 1] - v[k]);
  }
}

float TabulatedSpectrum::maxValue() const {
  return value_.empty() ? 0.0f : *std::max_element(value_.begin(), value_.end());
}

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
