#include "probe_table.hpp"

#include <cmath>
#include <cstdlib>

namespace mechgen::calibration {

namespace {

struct Field {
  std::string text;  ///< trimmed of blanks and a trailing carriage return
  std::size_t column;  ///< 1-based, of its first character (of the field when it is empty)
};

std::vector<Field> split(const std::string& line) {
  std::vector<Field> fields;
  std::size_t start = 0;
  for (;;) {
    const std::size_t end = std::min(line.find(',', start), line.size());
    std::size_t first = start, last = end;
    while (first < last && (line[first] == ' ' || line[first] == '\t')) ++first;
    while (last > first && (line[last - 1] == ' ' || line[last - 1] == '\t' || line[last - 1] == '\r')) --last;
    fields.push_back({line.substr(first, last - first), first + 1});
    if (end == line.size()) break;
    start = end + 1;
  }
  return fields;
}

[[noreturn]] void fail(const std::string& file, std::size_t line, std::size_t column, const std::string& what,
                       const std::string& text) {
  throw ProbeFileError(file + ":" + std::to_string(line) + ":" + std::to_string(column) + ": error: " + what + ": '" +
                       text + "'");
}

}  // namespace

ProbeTable parse_probe_table(const std::string& file, const std::string& text, const std::vector<std::string>& columns) {
  ProbeTable table;
  table.columns = columns;
  std::vector<std::size_t> index(columns.size(), 0);
  bool have_header = false;
  std::size_t header_fields = 0;
  std::size_t line_number = 0, start = 0;
  std::string header_line;
  while (start < text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    const std::string line = text.substr(start, end - start);
    start = end + 1;
    ++line_number;
    const std::size_t first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    const std::vector<Field> fields = split(line);
    if (!have_header) {
      have_header = true;
      header_fields = fields.size();
      header_line = line;
      for (std::size_t c = 0; c < columns.size(); ++c) {
        bool found = false;
        for (std::size_t f = 0; f < fields.size(); ++f) {
          if (fields[f].text != columns[c]) continue;
          if (found) fail(file, line_number, fields[f].column, "column '" + columns[c] + "' appears twice", fields[f].text);
          found = true;
          index[c] = f;
        }
        if (!found) fail(file, line_number, 1, "no column '" + columns[c] + "' in the header", line);
      }
      continue;
    }
    if (fields.size() < header_fields)
      fail(file, line_number, line.size() + 1,
           std::to_string(fields.size()) + " fields, the header has " + std::to_string(header_fields), line);
    std::vector<double> row(columns.size());
    for (std::size_t c = 0; c < columns.size(); ++c) {
      const Field& field = fields[index[c]];
      char* stop = nullptr;
      const double value = field.text.empty() ? 0.0 : std::strtod(field.text.c_str(), &stop);
      if (field.text.empty() || *stop != '\0') fail(file, line_number, field.column, "not a number", field.text);
      if (!std::isfinite(value)) fail(file, line_number, field.column, "not a finite number", field.text);
      row[c] = value;
    }
    table.rows.push_back(std::move(row));
  }
  if (!have_header) fail(file, line_number + 1, 1, "no header (the file is empty)", "");
  if (table.rows.empty()) fail(file, line_number + 1, 1, "no probes after the header", header_line);
  return table;
}

}  // namespace mechgen::calibration
