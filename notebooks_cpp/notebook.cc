#include "notebook.h"

#include <plplot/plstream.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "hpn/argument_error.h"
#include "hpn/atomic_file.h"
#include "hpn/report.h"
#include "hpn/studies/seeded_runs.h"
#include "hpn/worlds/world_registry.h"

namespace hpn::notebook {

namespace {

// Eight distinguishable colours (PLplot's cmap0 slots 2..9 are set to these).
constexpr int kPalette[8][3] = {{31, 119, 180}, {255, 127, 14}, {44, 160, 44},  {214, 39, 40},
                                {148, 103, 189}, {140, 86, 75}, {227, 119, 194}, {127, 127, 127}};

// A white page with black axes and the palette, ready for env().
void Setup(plstream& p, const std::filesystem::path& file) {
  p.sdev("svg");
  p.sfnam(file.c_str());
  p.scolbg(255, 255, 255);
  p.scol0(1, 0, 0, 0);
  for (int k = 0; k < 8; ++k) p.scol0(2 + k, kPalette[k][0], kPalette[k][1], kPalette[k][2]);
  p.init();
  p.schr(0, 0.8);
}

// Writes the legend entries as coloured text down the top-left corner.
void Legend(plstream& p, const std::vector<std::string>& labels) {
  for (size_t k = 0; k < labels.size(); ++k) {
    p.col0(2 + static_cast<int>(k % 8));
    p.mtex("t", -1.5 - 1.3 * static_cast<double>(k), 0.03, 0.0, labels[k].c_str());
  }
  p.col0(1);
}

constexpr int kMaxScatterPoints = 300;

double Transform(double v, bool log) { return log ? std::log10(std::max(v, 1e-300)) : v; }

// The range of values with a margin, so nothing sits on the frame.
std::pair<double, double> Range(double lo, double hi) {
  if (!(hi > lo)) {
    lo -= 0.5;
    hi += 0.5;
  }
  const double margin = 0.06 * (hi - lo);
  return {lo - margin, hi + margin};
}

}  // namespace

Notebook::Notebook(std::string name, int argc, char** argv) : name_(std::move(name)), out_(name_ + "_report") {
  int threads = 0;  // HPN_NUM_THREADS, else all cores
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--help" || arg == "-h") {
      std::printf("usage: %s [--seed S] [--quick] [--world W] [--preset P] [--habit-preset H] [--threads N] [--out DIR]\n\n"
                  "Runs the %s study and writes DIR/report.md (prose, tables, figures) and DIR/report.json.\n"
                  "  --seed S   seed of the world and the models (default 0)\n"
                  "  --quick    the small world (seconds, for checks)\n"
                  "  --world W  a registered world (default arm7; hpn generate --help lists them)\n"
                  "  --preset P, --habit-preset H  arm7's difficulty: default or droid-like (habits and noise);\n"
                  "             distinct or subtle (habits)\n"
                  "  --threads N  threads to use (default: HPN_NUM_THREADS, else all cores); results do not depend on it\n"
                  "  --out DIR  output folder (default %s_report)\n",
                  name_.c_str(), name_.c_str(), name_.c_str());
      std::exit(0);
    } else if (arg == "--quick") {
      quick_ = true;
    } else if ((arg == "--seed" || arg == "--out" || arg == "--world" || arg == "--preset" || arg == "--habit-preset" ||
                arg == "--threads") &&
               i + 1 < argc) {
      const std::string value = argv[++i];
      world_given_ = world_given_ || arg == "--world" || arg == "--preset" || arg == "--habit-preset";
      if (arg == "--threads") {
        threads = ParseThreadCount(value, "--threads");
      } else if (arg == "--out") {
        out_ = value;
      } else if (arg == "--world") {
        world_ = value;
      } else if (arg == "--preset") {
        world_flags_["preset"] = value;
      } else if (arg == "--habit-preset") {
        world_flags_["habit_preset"] = value;
      } else {
        try {
          seed_ = std::stoull(value);
        } catch (const std::exception&) {
          throw std::invalid_argument("--seed must be a non-negative integer, not '" + value + "'");
        }
      }
    } else {
      throw std::invalid_argument("unknown argument '" + arg +
                                  "' (use --seed S, --quick, --world W, --preset P, --habit-preset H, --threads N, "
                                  "--out DIR)");
    }
  }
  // The world must take the flags given: refused here, before any work, naming the flag.
  try {
    world_variant_ = VariantOf(*world_options().MakeWorld());
  } catch (const ArgumentError& e) {
    const std::string flag = e.argument() == "habit_preset" ? "--habit-preset" : "--" + e.argument();
    throw std::invalid_argument(flag + " " + e.detail());
  }
  thread_limit_ = std::make_unique<ThreadLimit>(threads > 0 ? threads : DefaultThreadCount());
  std::filesystem::create_directories(out_);
  json_ = {{"notebook", name_}, {"seed", seed_}, {"quick", quick_}, {"world_variant", world_variant_}};
}

std::string Notebook::VariantOf(const worlds::World& world) {
  // The difficulty a world reports (arm7's presets), else the world itself.
  const nlohmann::json report = world.ReportJson();
  if (!report.contains("difficulty")) return world.name();
  const nlohmann::json& d = report["difficulty"];
  // A named whole-world preset says it all; else the habit preset, if the default world
  // under it is this one (no other knob moved).
  const std::string preset = d.value("preset", "default"), habits = d.value("habit_preset", "custom");
  if (preset != "default" && preset != "custom") return preset;
  if (habits == "custom") return habits;
  return worlds::MakeWorld(world.name(), {{"habit_preset", habits}})->ReportJson() == report ? habits : "custom";
}

void Notebook::TakesNoWorld(const std::string& worlds) const {
  if (world_given_) {
    throw std::invalid_argument(name_ + " runs on " + worlds + ": it takes no --world, --preset or --habit-preset");
  }
}

studies::StudyWorldOptions Notebook::world_options() const {
  studies::StudyWorldOptions options =
      quick_ ? studies::StudyWorldOptions::Quick(world_) : studies::StudyWorldOptions::Default(world_);
  options.world_options.update(world_flags_);
  return options;
}

studies::PixelStudyOptions Notebook::pixel_options() const {
  studies::PixelStudyOptions options = quick_ ? studies::PixelStudyOptions::Quick(world_) : studies::PixelStudyOptions{};
  options.world = world_;
  options.world_options.update(world_flags_);
  options.seeds = quick_ ? std::vector<uint64_t>{seed_, seed_ + 1} : std::vector<uint64_t>{seed_, seed_ + 1, seed_ + 2};
  options.work_dir = out_ / "corpora";
  return options;
}

studies::AdaptationStudyOptions Notebook::adaptation_options() const {
  studies::AdaptationStudyOptions options;
  options.world = world_options();
  options.world_seed = seed_;
  return options;
}

void Notebook::Record(const nlohmann::json& report) {
  json_.update(report);
  json_["notebook"] = name_;
  json_["seed"] = seed_;
  json_["quick"] = quick_;
  json_["world_variant"] = world_variant_;
}

void Notebook::Markdown(const std::string& text) { markdown_ += text + "\n\n"; }

void Notebook::Table(const std::vector<std::string>& header, const std::vector<std::vector<std::string>>& rows) {
  std::string t = "|";
  for (const std::string& h : header) t += " " + h + " |";
  t += "\n|";
  for (size_t i = 0; i < header.size(); ++i) t += " --- |";
  for (const auto& row : rows) {
    t += "\n|";
    for (const std::string& cell : row) t += " " + cell + " |";
  }
  Markdown(t);
}

void Notebook::Csv(const std::string& name, const std::vector<std::string>& header,
                   const std::vector<std::vector<double>>& rows) {
  WriteTextFileAtomically(out_ / name, [&](std::ostream& out) {
    for (size_t i = 0; i < header.size(); ++i) out << (i ? "," : "") << header[i];
    out << "\n";
    for (const auto& row : rows) {
      for (size_t i = 0; i < row.size(); ++i) out << (i ? "," : "") << row[i];
      out << "\n";
    }
  });
  Markdown("Data: [" + name + "](" + name + ")");
}

void Notebook::LinePlot(const std::string& file, const std::string& title, const std::string& x_label,
                        const std::string& y_label, const std::vector<Series>& series, bool log_x, bool log_y) {
  double x_lo = std::numeric_limits<double>::infinity(), x_hi = -x_lo, y_lo = x_lo, y_hi = -x_lo;
  for (const Series& s : series) {
    for (size_t i = 0; i < s.x.size(); ++i) {
      const double e = s.err.empty() ? 0.0 : s.err[i];
      x_lo = std::min(x_lo, Transform(s.x[i], log_x));
      x_hi = std::max(x_hi, Transform(s.x[i], log_x));
      y_lo = std::min(y_lo, Transform(std::max(s.y[i] - e, log_y ? s.y[i] * 0.5 : s.y[i] - e), log_y));
      y_hi = std::max(y_hi, Transform(s.y[i] + e, log_y));
    }
  }
  const auto [xa, xb] = Range(x_lo, x_hi);
  const auto [ya, yb] = Range(y_lo, y_hi);
  WriteFileAtomically(out_ / file, [&](const std::filesystem::path& temp) {
    plstream p;
    Setup(p, temp);
    p.env(xa, xb, ya, yb, 0, (log_x ? 10 : 0) + (log_y ? 20 : 0));
    p.lab(x_label.c_str(), y_label.c_str(), title.c_str());
    std::vector<std::string> labels;
    for (size_t k = 0; k < series.size(); ++k) {
      const Series& s = series[k];
      const int n = static_cast<int>(s.x.size());
      std::vector<PLFLT> x(n), y(n), lo(n), hi(n);
      for (int i = 0; i < n; ++i) {
        const double e = s.err.empty() ? 0.0 : s.err[i];
        x[i] = Transform(s.x[i], log_x);
        y[i] = Transform(s.y[i], log_y);
        lo[i] = Transform(log_y ? std::max(s.y[i] - e, s.y[i] * 0.5) : s.y[i] - e, log_y);
        hi[i] = Transform(s.y[i] + e, log_y);
      }
      p.col0(2 + static_cast<int>(k % 8));
      p.line(n, x.data(), y.data());
      p.poin(n, x.data(), y.data(), 17);
      if (!s.err.empty()) p.erry(n, x.data(), lo.data(), hi.data());
      labels.push_back(s.label);
    }
    Legend(p, labels);
  });
  Markdown("![" + title + "](" + file + ")\n\n*" + title + "*");
}

void Notebook::BarPlot(const std::string& file, const std::string& title, const std::string& y_label,
                       const std::vector<std::string>& labels, const std::vector<double>& values,
                       const std::vector<double>& errors, bool log_y) {
  const int n = static_cast<int>(values.size());
  double y_hi = -std::numeric_limits<double>::infinity(), y_lo = std::numeric_limits<double>::infinity();
  for (int i = 0; i < n; ++i) {
    const double e = errors.empty() ? 0.0 : errors[i];
    y_hi = std::max(y_hi, Transform(values[i] + e, log_y));
    y_lo = std::min(y_lo, Transform(values[i], log_y));
  }
  const double base = log_y ? std::min(0.0, std::floor(y_lo)) : std::min(0.0, y_lo);
  const auto [ya, yb] = Range(base, y_hi);
  WriteFileAtomically(out_ / file, [&](const std::filesystem::path& temp) {
    plstream p;
    Setup(p, temp);
    // No numbered x axis: the bars carry their names.
    p.adv(0);
    p.vsta();
    p.wind(-0.6, n - 0.4, ya, yb);
    p.box("bc", 0.0, 0, log_y ? "bcnstlv" : "bcnstv", 0.0, 0);
    p.lab("", y_label.c_str(), title.c_str());
    for (int i = 0; i < n; ++i) {
      const double top = Transform(values[i], log_y);
      PLFLT bx[4] = {i - 0.35, i - 0.35, i + 0.35, i + 0.35}, by[4] = {base, top, top, base};
      p.col0(2 + i % 8);
      p.fill(4, bx, by);
      p.col0(1);
      if (!errors.empty()) {
        PLFLT x[1] = {static_cast<PLFLT>(i)}, lo[1] = {Transform(std::max(values[i] - errors[i], values[i] * 0.5), log_y)},
              hi[1] = {Transform(values[i] + errors[i], log_y)};
        p.erry(1, x, lo, hi);
      }
      p.ptex(i, ya + 0.03 * (yb - ya), 1.0, 0.0, 0.5, labels[i].c_str());
    }
  });
  Markdown("![" + title + "](" + file + ")\n\n*" + title + "*");
}

void Notebook::ScatterPlot(const std::string& file, const std::string& title, const std::string& x_label,
                           const std::string& y_label, const std::vector<PointSet>& sets) {
  double x_lo = std::numeric_limits<double>::infinity(), x_hi = -x_lo, y_lo = x_lo, y_hi = -x_lo;
  for (const PointSet& s : sets) {
    x_lo = std::min(x_lo, s.points.row(0).minCoeff());
    x_hi = std::max(x_hi, s.points.row(0).maxCoeff());
    y_lo = std::min(y_lo, s.points.row(1).minCoeff());
    y_hi = std::max(y_hi, s.points.row(1).maxCoeff());
  }
  const auto [xa, xb] = Range(x_lo, x_hi);
  const auto [ya, yb] = Range(y_lo, y_hi);
  WriteFileAtomically(out_ / file, [&](const std::filesystem::path& temp) {
    plstream p;
    Setup(p, temp);
    p.env(xa, xb, ya, yb, 0, 0);
    p.lab(x_label.c_str(), y_label.c_str(), title.c_str());
    std::vector<std::string> labels;
    for (size_t k = 0; k < sets.size(); ++k) {
      // At most kMaxScatterPoints per set, evenly strided: PLplot writes each symbol as an SVG
      // text glyph of ~400 bytes.
      const int total = static_cast<int>(sets[k].points.cols());
      const int stride = std::max(1, (total + kMaxScatterPoints - 1) / kMaxScatterPoints);
      const int n = (total + stride - 1) / stride;
      std::vector<PLFLT> x(n), y(n);
      for (int i = 0; i < n; ++i) {
        x[i] = sets[k].points(0, i * stride);
        y[i] = sets[k].points(1, i * stride);
      }
      p.col0(2 + static_cast<int>(k % 8));
      p.ssym(0, 0.45);
      p.poin(n, x.data(), y.data(), 17);
      labels.push_back(sets[k].label);
    }
    Legend(p, labels);
  });
  Markdown("![" + title + "](" + file + ")\n\n*" + title + "*");
}

void Notebook::HeatMap(const std::string& file, const std::string& title, const std::string& x_label,
                       const std::string& y_label, const Eigen::MatrixXd& values) {
  const int rows = static_cast<int>(values.rows()), cols = static_cast<int>(values.cols());
  WriteFileAtomically(out_ / file, [&](const std::filesystem::path& temp) {
    plstream p;
    Setup(p, temp);
    p.env(-0.5, cols - 0.5, rows - 0.5, -0.5, 0, 0);
    p.lab(x_label.c_str(), y_label.c_str(), title.c_str());
    // NaN cells (no value) are left white and marked "-".
    const Eigen::ArrayXXd finite = values.array().isFinite().select(values.array(), 0.0);
    const double lo = values.array().isFinite().select(values.array(), 1e300).minCoeff();
    const double top = values.array().isFinite().select(values.array(), -1e300).maxCoeff();
    const double hi = top > lo ? top : lo + 1.0;
    for (int r = 0; r < rows; ++r) {
      for (int c = 0; c < cols; ++c) {
        if (!std::isfinite(values(r, c))) {
          p.col0(1);
          p.ptex(c, r + 0.1, 1.0, 0.0, 0.5, "-");
          continue;
        }
        // A grey level per cell (white = lowest), its value written on it.
        const int level = static_cast<int>(std::lround(255.0 * (1.0 - 0.85 * (values(r, c) - lo) / (hi - lo))));
        p.scol0(15, level, level, 255);
        p.col0(15);
        PLFLT bx[4] = {c - 0.5, c - 0.5, c + 0.5, c + 0.5}, by[4] = {r - 0.5, r + 0.5, r + 0.5, r - 0.5};
        p.fill(4, bx, by);
        p.col0(1);
        p.ptex(c, r + 0.1, 1.0, 0.0, 0.5, Format(finite(r, c), 2).c_str());
      }
    }
  });
  Markdown("![" + title + "](" + file + ")\n\n*" + title + "*");
}

void Notebook::OutcomeGrid(const std::string& file, const std::string& title,
                           const std::vector<std::string>& row_labels, const std::vector<std::string>& column_labels,
                           const std::vector<std::vector<OutcomeCell>>& cells) {
  const int rows = static_cast<int>(row_labels.size()), cols = static_cast<int>(column_labels.size());
  // The row labels take the first `label` units of width, each column `column` units.
  const double label = 4.2, column = 2.0, width = label + column * cols;
  WriteFileAtomically(out_ / file, [&](const std::filesystem::path& temp) {
    plstream p;
    p.spage(0.0, 0.0, static_cast<PLINT>(140 * width), 60 * (rows + 3), 0, 0);
    Setup(p, temp);
    p.schr(0, 0.42);
    p.adv(0);
    p.vpor(0.01, 0.99, 0.02, 0.92);
    p.wind(0.0, width, rows + 1.0, 0.0);
    p.mtex("t", 1.2, 0.5, 0.5, title.c_str());
    const auto colour = [&](const std::string& level) {
      if (level == "strong") return std::array<int, 3>{120, 200, 120};
      if (level == "partial") return std::array<int, 3>{255, 205, 110};
      if (level == "weak") return std::array<int, 3>{200, 200, 200};
      if (level == "opposite") return std::array<int, 3>{235, 110, 110};
      return std::array<int, 3>{255, 255, 255};
    };
    p.col0(1);
    for (int c = 0; c < cols; ++c) {
      p.ptex(label + column * (c + 0.5), 0.65, 1.0, 0.0, 0.5, column_labels[c].c_str());
    }
    for (int r = 0; r < rows; ++r) {
      const double y = r + 1.0;
      p.col0(1);
      p.ptex(0.05, y + 0.58, 1.0, 0.0, 0.0, row_labels[r].c_str());
      for (int c = 0; c < cols; ++c) {
        const OutcomeCell& cell = cells[r][c];
        const auto [red, green, blue] = colour(cell.level);
        p.scol0(15, red, green, blue);
        p.col0(15);
        const double x = label + column * c;
        PLFLT bx[4] = {x + 0.03, x + 0.03, x + column - 0.03, x + column - 0.03}, by[4] = {y + 0.05, y + 0.95, y + 0.95, y + 0.05};
        p.fill(4, bx, by);
        p.col0(1);
        p.ptex(x + 0.5 * column, y + 0.4, 1.0, 0.0, 0.5, cell.text.c_str());
        if (!cell.level.empty()) p.ptex(x + 0.5 * column, y + 0.78, 1.0, 0.0, 0.5, cell.level.c_str());
      }
    }
  });
  Markdown("![" + title + "](" + file + ")\n\n*" + title + "*");
}

int Notebook::Finish() {
  json_["seconds"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  if (!json_.contains("hpn_format")) {
    // A notebook that composes several studies (or none) is its own report kind.
    nlohmann::json config = json_.contains("config") ? json_["config"] : nlohmann::json::object();
    config["seed"] = seed_;
    config["quick"] = quick_;
    config["world_variant"] = world_variant_;
    studies::StampReport(json_, "notebook", name_, std::move(config));
  }
  WriteJsonReport(json_, out_ / "report.json");
  WriteTextFileAtomically(out_ / "report.md", [&](std::ostream& out) {
    out << markdown_ << "---\n\nMachine-readable: [report.json](report.json). Reproduce: `" << name_
        << (quick_ ? " --quick" : "") << (world_ != studies::StudyWorldOptions{}.world ? " --world " + world_ : "")
        << (world_flags_.contains("preset") ? " --preset " + world_flags_["preset"].get<std::string>() : "")
        << (world_flags_.contains("habit_preset") ? " --habit-preset " + world_flags_["habit_preset"].get<std::string>() : "")
        << " --seed " << seed_
        << " --out DIR`.\n";
  });
  std::printf("%s: wrote %s\n", name_.c_str(), (out_ / "report.md").c_str());
  return 0;
}

std::string Format(double v, int digits) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*g", digits, v);
  return buffer;
}

std::string FormatMeanStd(double mean, double std, int digits) {
  return Format(mean, digits) + " +/- " + Format(std, 2);
}

std::string FormatMeanStd(const nlohmann::json& mean, const nlohmann::json& std, int digits) {
  if (!mean.is_number()) return "n/a";
  if (!std.is_number()) return Format(mean.get<double>(), digits);
  return FormatMeanStd(mean.get<double>(), std.get<double>(), digits);
}

std::string FormatMeanStd(const MeanAndStd& figure, int digits) {
  if (std::isnan(figure.mean)) return "n/a";
  if (std::isnan(figure.std)) return Format(figure.mean, digits);
  return FormatMeanStd(figure.mean, figure.std, digits);
}

std::string FormatInterval(const nlohmann::json& interval, int digits) {
  if (!interval.is_array() || interval.size() != 2) return "";
  return FormatInterval(Interval{interval[0].get<double>(), interval[1].get<double>()}, digits);
}

std::string FormatInterval(const std::optional<Interval>& interval, int digits) {
  if (!interval) return "";
  return "[" + Format(interval->low, digits) + ", " + Format(interval->high, digits) + "]";
}

int RunNotebook(const char* name, const char* title, void (*body)(Notebook&), int argc, char** argv) {
  try {
    Notebook nb(name, argc, argv);
    nb.Markdown(title);
    body(nb);
    return nb.Finish();
  } catch (const std::exception& e) {
    std::string message = e.what();
    std::replace(message.begin(), message.end(), '\n', ' ');
    std::fprintf(stderr, "%s: error: %s\n", name, message.c_str());
    return 1;
  }
}

}  // namespace hpn::notebook
