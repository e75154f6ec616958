// A small reader for the comma-separated logs the fit commands take: a header row naming the
// columns, then one row per sample. Every cell access names the file, line and column when the
// value is bad, so users can fix their data.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace tether::fit {

class CsvTable {
 public:
  /// Reads `path`; blank lines and lines starting with '#' are skipped. Throws InputError when
  /// the file cannot be read, is empty, or a row has another number of cells than the header.
  static CsvTable read(const std::string& path);

  const std::string& path() const { return path_; }
  const std::vector<std::string>& header() const { return header_; }
  size_t rows() const { return lines_.size(); }
  int line(size_t row) const { return lines_[row]; }

  /// Index of the column called `name`, or -1.
  int column(const std::string& name) const;
  /// Throws InputError (line of the header) listing `expected` when one of them is missing.
  void require(const std::vector<std::string>& expected) const;

  std::string cell(size_t row, int col) const { return std::string(view(row, col)); }
  bool empty(size_t row, int col) const { return view(row, col).empty(); }
  /// The cell as a finite number; InputError naming file, line and column otherwise.
  double number(size_t row, int col) const;

 private:
  std::string path_;
  int header_line_ = 1;
  std::vector<std::string> header_;
  // The file's text and each cell as (offset, length) into it, row after row: one allocation
  // for the whole table instead of a string per cell.
  std::shared_ptr<const char> text_;  ///< the file, mapped (or read when it cannot be)
  size_t text_size_ = 0;
  struct Span {
    uint32_t begin, size;
  };
  std::vector<Span> cells_;
  std::vector<int> lines_;

  std::string_view view(size_t row, int col) const {
    const Span s = cells_[row * header_.size() + static_cast<size_t>(col)];
    return std::string_view(text_.get() + s.begin, s.size);
  }
};

/// Parses a whole string as a finite double (no trailing characters); false otherwise.
bool parse_number(std::string_view text, double* value);

}  // namespace tether::fit
