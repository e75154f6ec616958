#include "csv_table.hpp"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>

#include "track_data.hpp"

namespace tether::fit {
namespace {

bool blank(char c) { return c == ' ' || c == '\t' || c == '\r'; }

std::string_view strip(std::string_view s) {
  size_t b = 0, e = s.size();
  while (b < e && blank(s[b])) ++b;
  while (e > b && blank(s[e - 1])) --e;
  return s.substr(b, e - b);
}

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (size_t i = 0; i < v.size(); ++i) s += (i ? "," : "") + v[i];
  return s;
}

}  // namespace

bool parse_number(std::string_view text, double* value) {
  // from_chars: no locale and no copy; it takes no leading '+', which strtod (and users) do.
  if (text.size() > 1 && text[0] == '+' && text[1] != '-' && text[1] != '+') text.remove_prefix(1);
  if (text.empty()) return false;
  double v = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc() || end != text.data() + text.size() || !std::isfinite(v)) return false;
  *value = v;
  return true;
}

CsvTable CsvTable::read(const std::string& path) {
  CsvTable t;
  t.path_ = path;
  // Mapped, not read: no copy, and the page cache's fault-around maps the file in a few steps
  // instead of a page fault per 4 KiB of a fresh buffer (which costs more than the parsing).
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw InputError(path, 0, std::string("cannot open file: ") + std::strerror(errno));
  struct stat st {};
  if (::fstat(fd, &st) != 0 || S_ISDIR(st.st_mode)) {
    ::close(fd);
    throw InputError(path, 0, "cannot read file: not a regular file");
  }
  if (S_ISREG(st.st_mode) && st.st_size > 0) {
    if (static_cast<uint64_t>(st.st_size) > UINT32_MAX) {
      ::close(fd);
      throw InputError(path, 0, "file larger than 4 GiB: split it, or record an MCAP log instead");
    }
    const size_t size = static_cast<size_t>(st.st_size);
    void* p = ::mmap(nullptr, size, PROT_READ, MAP_PRIVATE, fd, 0);
    if (p != MAP_FAILED) {
      t.text_ = std::shared_ptr<const char>(static_cast<const char*>(p), [size](const char* q) {
        ::munmap(const_cast<char*>(q), size);
      });
      t.text_size_ = size;
    }
  }
  if (!t.text_) {
    // A pipe, or a file that cannot be mapped: read it whole.
    std::string data;
    char buffer[1 << 16];
    for (ssize_t n; (n = ::read(fd, buffer, sizeof buffer)) != 0;) {
      if (n < 0) {
        if (errno == EINTR) continue;
        ::close(fd);
        throw InputError(path, 0, std::string("cannot read file: ") + std::strerror(errno));
      }
      data.append(buffer, static_cast<size_t>(n));
    }
    if (data.size() > UINT32_MAX) {
      ::close(fd);
      throw InputError(path, 0, "file larger than 4 GiB: split it, or record an MCAP log instead");
    }
    auto owned = std::make_shared<std::string>(std::move(data));
    t.text_size_ = owned->size();
    t.text_ = std::shared_ptr<const char>(owned, owned->data());
  }
  ::close(fd);
  const std::string_view text(t.text_.get(), t.text_size_);
  t.lines_.reserve(std::count(text.begin(), text.end(), '\n') + 1);
  int n = 0;
  bool have_header = false;
  // A UTF-8 byte order mark (spreadsheet exports) is not part of the first column's name.
  size_t pos = text.substr(0, 3) == "\xEF\xBB\xBF" ? 3 : 0;
  std::vector<Span> row;
  while (pos < text.size()) {
    size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    ++n;
    const std::string_view line = strip(text.substr(pos, end - pos));
    pos = end + 1;
    if (line.empty() || line[0] == '#') continue;
    row.clear();
    for (size_t start = 0;;) {
      const size_t comma = line.find(',', start);
      const std::string_view cell =
          strip(line.substr(start, comma == std::string_view::npos ? line.npos : comma - start));
      row.push_back({static_cast<uint32_t>(cell.data() - text.data()),
                     static_cast<uint32_t>(cell.size())});
      if (comma == std::string_view::npos) break;
      start = comma + 1;
    }
    if (!have_header) {
      for (const Span& c : row) t.header_.emplace_back(text.substr(c.begin, c.size));
      t.header_line_ = n;
      have_header = true;
      // Every cell ends in a ',' or a newline, so the text bounds the cells: a wide header
      // over many blank lines must not reserve lines x width (quadratic in the file size).
      t.cells_.reserve(std::min(t.lines_.capacity() * row.size(), text.size() + 1));
      continue;
    }
    if (row.size() != t.header_.size())
      throw InputError(path, n,
                       "row has " + std::to_string(row.size()) + " cells but the header (line " +
                           std::to_string(t.header_line_) + ") has " +
                           std::to_string(t.header_.size()) + ": " + join(t.header_));
    t.cells_.insert(t.cells_.end(), row.begin(), row.end());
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
  if (!parse_number(view(row, col), &v))
    throw InputError(path_, lines_[row],
                     "column '" + header_[col] + "': '" + cell(row, col) +
                         "' is not a finite number");
  if (std::abs(v) > kMaxFitMagnitude)
    throw InputError(path_, lines_[row],
                     "column '" + header_[col] + "': '" + cell(row, col) +
                         "' is too large: the fits take values up to 1e50 in magnitude (their "
                         "products overflow beyond); rescale the column");
  return v;
}

}  // namespace tether::fit
