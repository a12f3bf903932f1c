#pragma once
/// @file
/// Plots through gnuplot (Debian's gnuplot-nox; doc 06 measured 140-190 ms a plot, 5 MB):
/// one process per plot, the script on a pipe (never a terminal on stdin), the image on
/// stdout, gnuplot's messages on stderr. A plot that fails (gnuplot missing, a script
/// error, a warning such as a data file without valid points, no output) is an error that
/// names the plot, never a silent gap.

#include <string>
#include <string_view>

namespace tricert::reports {

/// Runs `gnuplot` on `script` and returns what it wrote to stdout (the image). Throws
/// IoError "plot '<plot>': ..." with gnuplot's own message.
std::string RunGnuplot(std::string_view script, std::string_view plot);

/// `text` as a gnuplot single-quoted string literal ('' for a quote).
std::string GnuplotQuote(std::string_view text);

}  // namespace tricert::reports
