#pragma once
// Graded diagnostics: an InputError stops the load with one message naming
// the place and the fix; warnings let the run go on and are printed once per
// kind with a count ("dropped 12 zero-area triangles"), at the end or, for
// the CLI, as they arise (Diagnostics::Reporting).
#include <cstddef>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace penumbra {

struct SourceLocation {
  std::string file;
  int line = 0;    // 1-based; 0 when unknown
  int column = 0;  // 1-based; 0 when unknown
  /// "file:line:col", or as much of it as is known.
  std::string str() const;
};

/// Thrown inside the loaders only; the library's entry points turn it into an Error.
class InputError : public std::runtime_error {
 public:
  InputError(const SourceLocation& where, const std::string& what, const std::string& fix = {});
  const SourceLocation& where() const { return where_; }

 private:
  SourceLocation where_;
};

class Diagnostics {
 public:
  /// When warnings reach the logger.
  enum class Reporting {
    /// All at flush(): for callers that read, count or print them themselves.
    AtFlush,
    /// A kind's first warning at once, while the work that raised it is still
    /// running (a long solve's user sees it then, not a minute later); flush()
    /// then prints only the counts of kinds that repeated.
    AsTheyArise,
  };

  explicit Diagnostics(Reporting reporting = Reporting::AtFlush) : reporting_(reporting) {}

  /// Records a warning of kind `key`; the first message of a kind is kept, later ones only counted.
  void warn(const std::string& key, const std::string& message);
  /// One line per kind, with "(N times)" when it repeated.
  std::vector<std::string> summary() const;
  std::size_t count(const std::string& key) const;
  std::size_t total() const;
  /// Prints through the logger, once, what has not been printed yet (AtFlush:
  /// the summary; AsTheyArise: the lines of kinds that repeated), and forgets it.
  void flush();

 private:
  struct Entry {
    std::string first;
    std::size_t count = 0;
  };
  Reporting reporting_;
  std::map<std::string, Entry> entries_;
  std::vector<std::string> order_;
};

}  // namespace penumbra
