#include "mesopart/analysis/csv.hpp"

#include <fmt/format.h>

#include <cmath>

#include "mesopart/core/error.hpp"

namespace mesopart {

std::string format_csv_number(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  return fmt::format("{:.10g}", value);
}

CsvTable::CsvTable(std::vector<std::string> columns) : columns_(std::move(columns)) {
  if (columns_.empty()) throw Error("a CSV table needs at least one column", "CsvTable");
  for (std::size_t c = 0; c < columns_.size(); ++c) {
    const std::string& name = columns_[c];
    if (name.empty() || name.find_first_of(",\"\n\r") != std::string::npos)
      throw Error(fmt::format("CSV column {} is named '{}'", c, name), "CsvTable",
                  "column names must be non-empty and contain no comma, quote or line break");
    if (c > 0) text_ += ',';
    text_ += name;
  }
  text_ += '\n';
}

void CsvTable::add_row(std::span<const double> values) {
  if (values.size() != columns_.size())
    throw Error(fmt::format("CSV row {} has {} values but the table has {} columns", rows_,
                            values.size(), columns_.size()),
                "CsvTable");
  for (std::size_t c = 0; c < values.size(); ++c) {
    if (c > 0) text_ += ',';
    text_ += format_csv_number(values[c]);
  }
  text_ += '\n';
  ++rows_;
}

void CsvTable::write(std::ostream& out) const {
  out << text_;
}

}  // namespace mesopart
