#include "csv_table.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <sstream>

#include "track_data.hpp"

namespace tether::fit {
namespace {

std::string strip(const std::string& s) {
  size_t b = 0, e = s.size();
  while (b < e && (s[b] == ' ' || s[b] == '\t' || s[b] == '\r')) ++b;
  while (e > b && (s[e - 1] == ' ' || s[e - 1] == '\t' || s[e - 1] == '\r')) --e;
  return s.substr(b, e - b);
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> cells;
  size_t start = 0;
  while (true) {
    const size_t comma = line.find(',', start);
    cells.push_back(strip(line.substr(start, comma == std::string::npos ? std::string::npos
                                                                        : comma - start)));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return cells;
}

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (size_t i = 0; i < v.size(); ++i) s += (i ? "," : "") + v[i];
  return s;
}

}  // namespace

bool parse_number(const std::string& text, double* value) {
  if (text.empty()) return false;
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (end != text.c_str() + text.size() || errno == ERANGE || !std::isfinite(v)) return false;
  *value = v;
  return true;
}

CsvTable CsvTable::read(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, "cannot open file");
  // One read and a hand split: istream per line costs more than the fit of 10,000 rows.
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  CsvTable t;
  t.path_ = path;
  int n = 0;
  bool have_header = false;
  size_t pos = 0;
  while (pos < text.size()) {
    size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    ++n;
    const std::string s = strip(text.substr(pos, end - pos));
    pos = end + 1;
    if (s.empty() || s[0] == '#') continue;
    std::vector<std::string> cells = split(s);
    if (!have_header) {
      t.header_ = std::move(cells);
      t.header_line_ = n;
      have_header = true;
      continue;
    }
    if (cells.size() != t.header_.size())
      throw InputError(path, n, "row has " + std::to_string(cells.size()) + " cells but the header (line " +
                                    std::to_string(t.header_line_) + ") has " +
                                    std::to_string(t.header_.size()) + ": " + join(t.header_));
    t.rows_.push_back(std::move(cells));
    t.lines_.push_back(n);
  }
  if (!have_header) throw InputError(path, 0, "empty file: expected a header line and data rows");
  return t;
}

int CsvTable::column(const std::string& name) const {
  for (size_t i = 0; i < header_.size(); ++i)
    if (header_[i] == name) return static_cast<int>(i);
  return -1;
}

void CsvTable::require(const std::vector<std::string>& expected) const {
  for (const std::string& name : expected)
    if (column(name) < 0)
      throw InputError(path_, header_line_,
                       "missing column '" + name + "': expected a header with columns " +
                           join(expected) + ", got " + join(header_));
}

double CsvTable::number(size_t row, int col) const {
  double v = 0;
  if (!parse_number(rows_[row][col], &v))
    throw InputError(path_, lines_[row],
                     "column '" + header_[col] + "': '" + rows_[row][col] +
                         "' is not a finite number");
  return v;
}

}  // namespace tether::fit
