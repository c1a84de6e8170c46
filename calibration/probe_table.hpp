// The probe table `mechgen calibrate --probes FILE` reads (docs/calibration.md): CSV with a
// header; the columns it needs are named, others are ignored; every value a finite number.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

namespace mechgen::calibration {

/// A bad probe file: the message is "FILE:LINE:COLUMN: error: what: 'offending text'".
struct ProbeFileError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct ProbeTable {
  std::vector<std::string> columns;        ///< the requested columns, in the requested order
  std::vector<std::vector<double>> rows;   ///< one value per requested column
};

/// Parses `text` (the content of `file`, named in messages). Blank lines and lines starting
/// with '#' are skipped; the first other line is the header. Throws ProbeFileError for a missing
/// column, a duplicated one, a row with too few fields, a value that is not a finite number, or
/// a table without rows.
ProbeTable parse_probe_table(const std::string& file, const std::string& text, const std::vector<std::string>& columns);

}  // namespace mechgen::calibration
