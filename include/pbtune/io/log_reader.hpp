// CSV logs of positions and inputs for identification.
#pragma once

#include <string>
#include <vector>

#include "pbtune/identify/identify.hpp"

namespace pbtune {

// One column of a log: its header name and the factor that takes it to SI.
struct Column {
  std::string name;
  double scale{1.0};
};

// Where a log's quantities are in its CSV file (an identify config's log entry).
struct LogSpec {
  std::string file;
  Column time;                    // to s
  std::vector<Column> positions;  // n, to rad (m)
  std::vector<Column> inputs;     // m, to N m (N)
};

// Reads a CSV log: '#' comment lines and blank lines before a header row of column names, then
// one comma-separated row per sample, any column order, extra columns ignored. Rows are counted
// as lines of the file from 1. Throws InputError ("<file>: row 12: column 'u1': ...") for a
// missing column, a field that is not a finite number, a short row, a time that does not
// increase, an interval more than 25% away from the median one, or fewer than 3 samples.
LogData ReadLog(const LogSpec& spec, const Plant& plant);
// The same from the file's content `text` (spec.file names it in messages); a leading UTF-8
// byte-order mark is accepted.
LogData ReadLogText(std::string text, const LogSpec& spec, const Plant& plant);

}  // namespace pbtune
