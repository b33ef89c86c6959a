#include "sim/report.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "sim/gnuplot.hpp"
#include "sim/sweep.hpp"
#include "worlds/loader.hpp"

namespace quadsim::sim {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// the palette of the figures, one colour per planner or series
const char* const kColours[] = {"#4477aa", "#cc6677", "#228833", "#ccbb44", "#66ccee", "#aa3377"};
const char* colour(size_t k) { return kColours[k % (sizeof kColours / sizeof *kColours)]; }

json readJsonFile(const fs::path& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path.string() + ": cannot read");
  try {
    return json::parse(in);
  } catch (const json::exception& e) {
    throw InputError(path.string() + ": not JSON (" + e.what() + ")");
  }
}

// the lines of a JSON-lines file, each parsed (a broken line named)
std::vector<json> readJsonLines(const fs::path& path) {
  std::vector<json> out;
  std::ifstream in(path);
  int number = 0;
  for (std::string line; std::getline(in, line);) {
    ++number;
    if (line.empty()) continue;
    try {
      out.push_back(json::parse(line));
    } catch (const json::exception&) {
      throw InputError(path.string() + ":" + std::to_string(number) + ": not a JSON line");
    }
  }
  return out;
}

std::string text(double v) {
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

// ---- a flight ----

struct Sample {
  double t, speed, tracking, clearance;
};

// the timeline's time, speed, tracking error and clearance columns
std::vector<Sample> readTimeline(const fs::path& path) {
  std::ifstream in(path);
  std::string header;
  if (!std::getline(in, header)) throw InputError(path.string() + ": empty");
  std::vector<std::string> names;
  std::stringstream hs(header);
  for (std::string n; std::getline(hs, n, ',');) names.push_back(n);
  const auto column = [&](const std::string& name) {
    const auto it = std::find(names.begin(), names.end(), name);
    if (it == names.end()) throw InputError(path.string() + ":1: no column '" + name + "'");
    return static_cast<size_t>(it - names.begin());
  };
  const size_t t = column("t"), vx = column("vx"), vy = column("vy"), vz = column("vz"),
               err = column("tracking_error_m"), clr = column("clearance_m");
  std::vector<Sample> rows;
  int number = 1;
  for (std::string line; std::getline(in, line);) {
    ++number;
    if (line.empty()) continue;
    std::vector<double> v;
    std::stringstream ls(line);
    for (std::string cell; std::getline(ls, cell, ',');) {
      char* end = nullptr;
      const double x = std::strtod(cell.c_str(), &end);
      v.push_back(end != cell.c_str() && *end == '\0' ? x
                                                      : std::numeric_limits<double>::quiet_NaN());
    }
    if (v.size() != names.size() || !std::isfinite(v[t]))
      throw InputError(path.string() + ":" + std::to_string(number) + ": not a timeline row (" +
                       std::to_string(names.size()) + " columns, a time first)");
    rows.push_back(
        {v[t], std::sqrt(v[vx] * v[vx] + v[vy] * v[vy] + v[vz] * v[vz]), v[err], v[clr]});
  }
  if (rows.empty()) throw InputError(path.string() + ": no rows");
  return rows;
}

std::string flightFigure(const fs::path& dir, const fs::path& out) {
  const json summary = readJsonFile(dir / "summary.json");
  const std::vector<Sample> rows = readTimeline(dir / "timeline.csv");
  std::vector<std::pair<double, std::string>> marks;  // time, replan | emergency_stop
  if (fs::exists(dir / "events.jsonl"))
    for (const json& e : readJsonLines(dir / "events.jsonl")) {
      if (e.value("type", std::string()) != "planner" || !e.contains("t")) continue;
      const std::string o = e.value("outcome", std::string());
      if (o == "replanned" || o == "resumed" || o == "repositioned")
        marks.push_back({e["t"].get<double>(), "replan"});
      else if (o == "emergency_stop")
        marks.push_back({e["t"].get<double>(), "emergency_stop"});
    }
  fs::create_directories(out / "data");
  const fs::path dat = out / "data" / "flight.dat";
  {
    std::ofstream f(dat);
    f << "# t_s speed_mps tracking_error_m clearance_m\n";
    for (const Sample& s : rows)
      f << text(s.t) << ' ' << text(s.speed) << ' ' << text(s.tracking) << ' ' << text(s.clearance)
        << '\n';
  }
  std::ostringstream gp;
  const std::string world = summary.value("world", std::string("flight"));
  const std::string planner = summary.value("planner", std::string());
  const bool success = summary.value("success", false);
  gp << "set multiplot layout 3,1 title "
     << gnuplotQuoted(
            world + (planner.empty() ? "" : " (" + planner + ")") + ": " +
            (success ? "success" : summary.value("failure_reason", std::string("failed"))))
     << "\nset grid\nset key top right\nset xrange [" << text(rows.front().t) << ":"
     << text(rows.back().t) << "]\nset lmargin 10\n";
  for (const auto& [t, kind] : marks)
    gp << "set arrow from " << text(t) << ", graph 0 to " << text(t)
       << ", graph 1 nohead lw 1 lc rgb " << (kind == "replan" ? "'#66aa55'" : "'#dd2222'")
       << (kind == "replan" ? " dt 3" : "") << "\n";
  const std::string file = gnuplotQuoted(dat.string());
  gp << "set ylabel 'speed (m/s)'\n"
     << "plot " << file << " using 1:2 with lines lw 2 lc rgb '#4477aa' title 'speed', "
     << "NaN with lines lc rgb '#66aa55' dt 3 title 'replan', "
     << "NaN with lines lc rgb '#dd2222' title 'emergency stop'\n"
     << "set ylabel 'tracking error (m)'\n"
     << "plot " << file << " using 1:3 with lines lw 2 lc rgb '#cc6677' title 'tracking error'\n"
     << "set ylabel 'clearance (m)'\nset xlabel 'time (s)'\n"
     << "plot " << file << " using 1:4 with lines lw 2 lc rgb '#228833' title "
     << "'clearance of the vehicle envelope', 0 with lines lc rgb 'black' dt 2 notitle\n"
     << "unset multiplot\n";
  drawFigure(out.string(), "flight", 1200, 900, gp.str());
  return (out / "flight.png").string();
}

// ---- a sweep ----

// one value per line into data/NAME.dat; false when there are none
bool writeValues(const fs::path& file, const std::vector<double>& values) {
  std::ofstream f(file);
  for (double v : values)
    if (std::isfinite(v)) f << text(v) << '\n';
  return std::any_of(values.begin(), values.end(), [](double v) { return std::isfinite(v); });
}

// boxplots, one per planner, of the values in data files (an empty panel saying so when none)
std::string boxplots(const std::vector<std::string>& planners,
                     const std::vector<std::pair<std::string, bool>>& files,
                     const std::string& what, bool log_scale) {
  std::ostringstream gp, xtics;
  std::string plots;
  for (size_t k = 0; k < planners.size(); ++k) {
    xtics << (k ? ", " : "") << gnuplotQuoted(planners[k]) << ' ' << k;
    if (files[k].second)
      plots += (plots.empty() ? "" : ", ") + gnuplotQuoted(files[k].first) + " using (" +
               std::to_string(k) + "):1 lc rgb '" + colour(k) + "' notitle";
  }
  gp << "set xtics (" << xtics.str() << ")\nset xrange [-0.6:" << planners.size() - 0.4 << "]\n"
     << "set style data boxplot\nset style boxplot outliers pointtype 7\nset pointsize 0.3\n"
     << "set style fill solid 0.5 border -1\nset boxwidth 0.5\nset ylabel " << gnuplotQuoted(what)
     << "\n";
  if (plots.empty())
    gp << "unset logscale y\nset yrange [0:1]\nset label 1 'none' at graph 0.5, graph 0.5 center\n"
       << "plot 2 notitle\nunset label 1\n";
  else
    gp << (log_scale ? "set logscale y\n" : "unset logscale y\n") << "set yrange [*:*]\nplot "
       << plots << "\n";
  gp << "unset logscale y\n";
  return gp.str();
}

// the success rate per planner with its interval: success.png
std::string successFigure(const json& sweep, const std::vector<std::string>& planners,
                          const fs::path& data, const fs::path& out, const std::string& where) {
  std::ofstream f(data / "success.dat");
  for (size_t k = 0; k < planners.size(); ++k) {
    const json& b = sweep["results"].at(planners[k]);
    f << k << ' ' << b.at("success_rate").get<double>() << ' '
      << b.at("success_rate_ci95")[0].get<double>() << ' '
      << b.at("success_rate_ci95")[1].get<double>() << ' ' << b.at("successes").get<int>() << ' '
      << b.at("runs").get<int>() << '\n';
  }
  f.close();  // before gnuplot reads it
  std::ostringstream gp, xtics;
  for (size_t k = 0; k < planners.size(); ++k)
    xtics << (k ? ", " : "") << gnuplotQuoted(planners[k]) << ' ' << k;
  const std::string file = gnuplotQuoted((data / "success.dat").string());
  gp << "set title " << gnuplotQuoted("Success rate, " + where + " (Wilson 95 % interval)")
     << "\nset yrange [0:1.1]\nset xrange [-0.6:" << planners.size() - 0.4 << "]\nset xtics ("
     << xtics.str() << ")\nset style fill solid 0.6 border -1\nset boxwidth 0.6\nunset key\n"
     << "set grid ytics\nset ylabel 'success rate'\nplot " << file
     << " using 1:2 with boxes lc rgb '#4477aa', '' using 1:2:3:4 with yerrorbars lc rgb "
        "'black' pt 0 lw 2, '' using 1:(0.05):(sprintf('%d/%d', $5, $6)) with labels "
        "tc rgb 'white'\n";
  drawFigure(out.string(), "success", 900, 560, gp.str());
  return (out / "success.png").string();
}

std::vector<std::string> sweepFigures(const fs::path& dir, const fs::path& out) {
  const json sweep = readJsonFile(dir / "sweep.json");
  if (!sweep.contains("results") || !sweep["results"].is_object())
    throw InputError((dir / "sweep.json").string() + ": no results (not a quadsim sweep)");
  const std::vector<json> runs = readJsonLines(dir / "runs.jsonl");
  std::vector<std::string> planners;
  for (const auto& [name, block] : sweep["results"].items()) planners.push_back(name);
  if (sweep.contains("planners") && sweep["planners"].is_array())
    planners = sweep["planners"].get<std::vector<std::string>>();
  const fs::path data = out / "data";
  fs::create_directories(data);
  const std::string where = "seeds " + sweep.value("seeds", std::string("?")) + " at " +
                            text(sweep.value("density", 0.0)) + " pillars/m²";
  std::vector<std::string> written;

  written.push_back(successFigure(sweep, planners, data, out, where));

  // per local plan: optimize time; per replanning step: its whole time
  std::vector<std::pair<std::string, bool>> optimize, step, speed, clearance;
  for (size_t k = 0; k < planners.size(); ++k) {
    std::vector<double> o, s, v, c;
    for (const json& r : runs) {
      if (r.value("planner", std::string()) != planners[k]) continue;
      if (r.contains("optimize_ms_per_replan"))
        for (const json& x : r["optimize_ms_per_replan"]) o.push_back(x.get<double>());
      if (r.contains("replan_ms_per_replan"))
        for (const json& x : r["replan_ms_per_replan"]) s.push_back(x.get<double>());
      if (r.contains("avg_mission_speed_mps") && r["avg_mission_speed_mps"].is_number())
        v.push_back(r["avg_mission_speed_mps"].get<double>());
      if (r.contains("min_clearance_m") && r["min_clearance_m"].is_number())
        c.push_back(r["min_clearance_m"].get<double>());
    }
    const std::string i = std::to_string(k);
    const auto put = [&](const char* name, const std::vector<double>& values, auto& list) {
      const fs::path file = data / (std::string(name) + "_" + i + ".dat");
      list.push_back({file.string(), writeValues(file, values)});
    };
    put("optimize_ms", o, optimize);
    put("replan_ms", s, step);
    put("speed", v, speed);
    put("clearance", c, clearance);
  }
  {
    std::ostringstream gp;
    gp << "set multiplot layout 1,2 title " << gnuplotQuoted("Per replan, " + where) << "\n"
       << "set grid ytics\nset title 'optimize time per local plan (log scale)'\n"
       << boxplots(planners, optimize, "ms", true)
       << "set title 'whole replanning step: check, grids, plans (log scale)'\n"
       << boxplots(planners, step, "ms", true) << "unset multiplot\n";
    drawFigure(out.string(), "per_replan", 1400, 560, gp.str());
    written.push_back((out / "per_replan.png").string());
  }
  {
    std::ostringstream gp;
    gp << "set multiplot layout 1,2 title " << gnuplotQuoted("Per flight, " + where) << "\n"
       << "set grid ytics\nset title 'average speed in the mission'\n"
       << boxplots(planners, speed, "m/s", false)
       << "set title 'minimum clearance of the vehicle envelope (dashed: 0.10 m)'\n"
       << "set arrow 1 from graph 0, first 0.1 to graph 1, first 0.1 nohead dt 2 lc rgb 'black'\n"
       << boxplots(planners, clearance, "m", false) << "unset arrow 1\nunset multiplot\n";
    drawFigure(out.string(), "runs", 1400, 560, gp.str());
    written.push_back((out / "runs.png").string());
  }
  return written;
}

// ---- a density sweep ----

std::string densityFigure(const fs::path& dir, const fs::path& out) {
  const json d = readJsonFile(dir / "densities.json");
  if (!d.contains("results") || !d["results"].is_array())
    throw InputError((dir / "densities.json").string() +
                     ": no results (not a quadsim density sweep)");
  std::vector<std::string> planners;
  std::map<std::string, std::vector<const json*>> rows;
  for (const json& r : d["results"]) {
    const std::string p = r.at("planner");
    if (!rows.count(p)) planners.push_back(p);
    rows[p].push_back(&r);
  }
  fs::create_directories(out / "data");
  std::ostringstream gp;
  std::string plots;
  for (size_t k = 0; k < planners.size(); ++k) {
    const fs::path file = out / "data" / ("density_" + std::to_string(k) + ".dat");
    std::ofstream f(file);
    for (const json* r : rows[planners[k]])
      f << text(r->at("density").get<double>()) << ' ' << r->at("success_rate").get<double>() << ' '
        << r->at("success_rate_ci95")[0].get<double>() << ' '
        << r->at("success_rate_ci95")[1].get<double>() << '\n';
    const std::string q = gnuplotQuoted(file.string());
    plots += (plots.empty() ? "" : ", ") + q + " using 1:2 with linespoints lw 2 pt 7 lc rgb '" +
             colour(k) + "' title " + gnuplotQuoted(planners[k]) + ", " + q +
             " using 1:2:3:4 with yerrorbars lc rgb '" + colour(k) + "' pt 0 notitle";
  }
  gp << "set title "
     << gnuplotQuoted("Success rate against forest density, seeds " +
                      d.value("seeds", std::string("?")) + " (Wilson 95 % intervals)")
     << "\nset xlabel 'pillars per m²'\nset ylabel 'success rate'\nset yrange [0:1.05]\n"
     << "set offsets graph 0.05, graph 0.05, 0, 0\nset grid\nset key bottom left\nplot " << plots
     << "\n";
  drawFigure(out.string(), "success_vs_density", 900, 600, gp.str());
  return (out / "success_vs_density.png").string();
}

}  // namespace

std::vector<std::string> runReport(const ReportOptions& o) {
  const fs::path dir(o.dir);
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw InputError(o.dir + ": no such directory");
  const bool flight = fs::exists(dir / "summary.json") && fs::exists(dir / "timeline.csv");
  const bool sweep = fs::exists(dir / "sweep.json") && fs::exists(dir / "runs.jsonl");
  const bool densities = fs::exists(dir / "densities.json");
  // density folders without densities.json (shards merged per density): summarized here
  const std::vector<std::string> density_folders = densityFolders(o.dir);
  if (!flight && !sweep && !densities && density_folders.empty())
    throw InputError(o.dir +
                     ": not a flight, sweep or density-sweep folder (none of "
                     "summary.json + timeline.csv, sweep.json + runs.jsonl, "
                     "densities.json, density_D/sweep.json)");
  requireGnuplot("report");
  const fs::path out = o.out.empty() ? dir / "report" : fs::path(o.out);
  // each kind's files are read and checked before its figures are drawn
  std::vector<std::string> written;
  if (!densities && !density_folders.empty()) {
    fs::create_directories(out / "data");
    writeDensitySummary(density_folders, (out / "data" / "densities.json").string());
    written.push_back(densityFigure(out / "data", out));
  } else if (densities) {
    written.push_back(densityFigure(dir, out));
  }
  if (sweep)
    for (const std::string& f : sweepFigures(dir, out)) written.push_back(f);
  if (flight) written.push_back(flightFigure(dir, out));
  return written;
}

}  // namespace quadsim::sim
