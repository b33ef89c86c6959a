#pragma once
// Figures through gnuplot (Debian's gnuplot-nox): a check that it is there, and a figure script
// run once per format (PNG through cairo, SVG).

#include <string>

namespace quadsim::sim {

/// InputError naming `command` when gnuplot cannot be run.
void requireGnuplot(const std::string& command);

/// Writes DATA/`name`.gp (DATA: `data_dir`, or `dir`/data when empty), which draws `body`
/// (gnuplot commands, data files named by path) into `dir`/`name`.png and `dir`/`name`.svg at
/// width x height px, and runs it with gnuplot; its messages go to DATA/`name`.log.
/// std::runtime_error when gnuplot fails.
void drawFigure(const std::string& dir, const std::string& name, int width, int height,
                const std::string& body, const std::string& data_dir = "");

/// `text` quoted for a gnuplot string in single quotes.
std::string gnuplotQuoted(const std::string& text);

}  // namespace quadsim::sim
