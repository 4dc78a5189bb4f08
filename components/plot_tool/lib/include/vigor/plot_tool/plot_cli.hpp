#pragma once
// `vigor plot FILE --out DIR`: the command line of vigor_plot, testable without a process.
#include <ostream>

namespace vigor::plot_tool {

// Prints one line per figure on `out` (the file written and what it shows, or why it was
// skipped) and problems on `err`. Exit code: 0 when at least one figure was written, 1 when
// none could be (or FILE is not a readable recording), 2 for a bad command line.
int run_plot_command(int argc, const char* const* argv, std::ostream& out, std::ostream& err);

}  // namespace vigor::plot_tool
