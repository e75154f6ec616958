// Diagnostics: every problem found before a run, each with its place in the graph file.
#pragma once

#include <string>
#include <vector>

namespace tether {

struct Location {
  std::string file;  ///< empty for graphs built in code
  int line = 0;      ///< 1-based; 0 when unknown
  int column = 0;
};

struct Diagnostic {
  Location where;
  std::string message;  ///< what is wrong, and how to fix it

  /// `FILE:LINE:COL: error: MESSAGE`, as compilers print it.
  std::string format() const;
};

class Diagnostics {
 public:
  void error(const Location& where, std::string message) {
    items_.push_back({where, std::move(message)});
  }
  bool ok() const { return items_.empty(); }
  const std::vector<Diagnostic>& items() const { return items_; }
  std::string format() const;  ///< one line per diagnostic

 private:
  std::vector<Diagnostic> items_;
};

/// Up to `max` candidates closest to `name` by edit distance, for "did you mean" hints.
std::vector<std::string> closest_names(const std::string& name,
                                       const std::vector<std::string>& candidates,
                                       size_t max = 3);
/// ", did you mean 'a' or 'b'?" or "" when nothing is close.
std::string did_you_mean(const std::string& name, const std::vector<std::string>& candidates);

}  // namespace tether
