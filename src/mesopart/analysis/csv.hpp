// CsvTable: a tiny CSV writer (one header line, then rows of numbers printed with %.10g) that
// every analysis uses for its output, so all result files look alike and scripts/plot.py
// reads them all the same way. The text is built in a string; write() sends it to a stream.
#pragma once
#include <cstddef>
#include <initializer_list>
#include <ostream>
#include <span>
#include <string>
#include <vector>

namespace mesopart {

/// A number as CSV text: %.10g, with "nan", "inf" and "-inf" for the non-finite values
/// (Python's float() and numpy read all of them back).
std::string format_csv_number(double value);

class CsvTable {
 public:
  /// Column names; they must be non-empty and free of commas, quotes and line breaks.
  explicit CsvTable(std::vector<std::string> columns);

  /// Appends one row; it must have exactly one value per column.
  void add_row(std::span<const double> values);
  void add_row(std::initializer_list<double> values) {
    add_row(std::span<const double>(values.begin(), values.size()));
  }

  const std::vector<std::string>& columns() const { return columns_; }
  std::size_t rows() const { return rows_; }
  /// The whole table: header line and rows, each line ending in '\n'.
  const std::string& str() const { return text_; }
  void write(std::ostream& out) const;

 private:
  std::vector<std::string> columns_;
  std::string text_;
  std::size_t rows_ = 0;
};

}  // namespace mesopart
