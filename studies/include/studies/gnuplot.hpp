#pragma once
#include <filesystem>
#include <string>
#include <string_view>

// Running gnuplot (Debian package gnuplot-nox, which has the pngcairo and svg
// terminals) for report figures and drawings, and the quoting that a gnuplot
// script and the shell command running it need. The image is drawn under a
// temporary name and renamed into place only when gnuplot succeeded, so a
// failed drawing never leaves a complete-looking file.
namespace studies {

// A string literal for a gnuplot script: single quotes, '' for a quote inside.
std::string gnuplot_string(std::string_view s);

// A word for /bin/sh: single quotes, '\'' for a quote inside.
std::string shell_word(std::string_view s);

// "<dir>/<stem>.part<ext>": where a script draws `image` until gnuplot succeeded.
std::filesystem::path gnuplot_part_path(const std::filesystem::path& image);

// Runs a gnuplot script whose output is gnuplot_part_path(image), then renames
// that file to image. Throws std::runtime_error, one line, when gnuplot is
// missing (naming the package), fails (with its own message) or writes nothing.
void run_gnuplot(const std::string& script, const std::filesystem::path& image);

// Whether a gnuplot executable can be run.
bool gnuplot_available();

}  // namespace studies
