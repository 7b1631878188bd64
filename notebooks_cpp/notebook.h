// Helpers every notebook in notebooks_cpp/ shares: its command line (--seed, --quick,
// --out DIR), the human report (DIR/report.md with prose, tables and figures) beside the
// machine one (DIR/report.json), CSV tables, and SVG plots drawn with PLplot (axes
// labelled, error bars for mean +/- std). Every file is written atomically.
//
//   HPN_NOTEBOOK("interventions", "# Interventions\n\n...") {
//     nb.Markdown("Shuffling the actions ...");
//     nb.Table({"intervention", "ratio"}, rows);
//     nb.BarPlot("ratios.svg", "Interventions", "MSE_x / MSE_true", labels, means, stds, true);
//     nb.json()["ratios"] = ...;
//   }
#ifndef HPN_NOTEBOOKS_CPP_NOTEBOOK_H_
#define HPN_NOTEBOOKS_CPP_NOTEBOOK_H_

#include <chrono>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "hpn/studies/adaptation_studies.h"
#include "hpn/studies/pixel_studies.h"
#include "hpn/studies/study_context.h"
#include "hpn/studies/study_world.h"
#include "hpn/statistics.h"
#include "hpn/threads.h"

namespace hpn::notebook {

// One curve of a line plot: y (and optional +/- err) over x.
struct Series {
  std::string label;
  std::vector<double> x, y, err;
};

// A set of 2-D points of a scatter plot (2 x N).
struct PointSet {
  std::string label;
  Eigen::MatrixXd points;
};

class Notebook {
 public:
  // Parses --seed S, --quick, --world W (a registered world, default arm7), --preset P and --habit-preset H
  // (arm7's difficulty), --threads N and --out DIR (default: <name>_report); --help prints the usage and
  // exits 0; throws std::invalid_argument for anything else, and for a flag the world does not take.
  Notebook(std::string name, int argc, char** argv);

  uint64_t seed() const { return seed_; }
  bool quick() const { return quick_; }
  const std::filesystem::path& out() const { return out_; }
  // The machine report; "notebook", "seed" and "quick" are filled in.
  nlohmann::json& json() { return json_; }
  // What the reports call the world: arm7's difficulty (distinct, the default; subtle; droid-like;
  // custom), else the world's name (stack).
  const std::string& world_variant() const { return world_variant_; }
  // The study world of --world at the notebook's size (--quick: the small one) and its flags.
  studies::StudyWorldOptions world_options() const;
  // For a notebook whose worlds are its own (the stack studies, the toys, the ladder):
  // throws std::invalid_argument, saying `worlds`, if --world, --preset or --habit-preset
  // was given, so that none is ignored.
  void TakesNoWorld(const std::string& worlds) const;
  // The adaptation studies' options on that world, drawn from --seed.
  studies::AdaptationStudyOptions adaptation_options() const;
  // The pixel studies' options: Quick() under --quick (seeds S, S+1), the defaults
  // otherwise (seeds S, S+1, S+2), the rendered corpora in DIR/corpora.
  studies::PixelStudyOptions pixel_options() const;
  // A pixel study (RunPixelNuisanceStudy, ...) on `options`, recorded; its rendered corpora
  // are removed afterwards (they are large; the report holds their configuration).
  template <typename Run>
  studies::SeededRuns<Run> RecordPixelStudy(
      studies::SeededRuns<Run> (*study)(const studies::PixelStudyOptions&, const studies::StudyContext&),
      const studies::PixelStudyOptions& options) {
    studies::SeededRuns<Run> runs = study(options, context());
    std::filesystem::remove_all(options.work_dir);
    Record(runs.report);
    return runs;
  }
  // What the notebook's studies are stamped with.
  studies::StudyContext context() const { return {"notebook " + name_, nullptr}; }
  // A study's report into json(), keeping "notebook", "seed" and "quick".
  void Record(const nlohmann::json& report);

  void Markdown(const std::string& text);
  void Table(const std::vector<std::string>& header, const std::vector<std::vector<std::string>>& rows);
  // Writes DIR/name (a header row, then the rows) and links it from the report.
  void Csv(const std::string& name, const std::vector<std::string>& header,
           const std::vector<std::vector<double>>& rows);

  // Plots into DIR/file (SVG) and shows it in the report with `title` as the caption.
  // Scatter plots draw at most 300 points per set (evenly strided); the CSVs keep all.
  void LinePlot(const std::string& file, const std::string& title, const std::string& x_label,
                const std::string& y_label, const std::vector<Series>& series, bool log_x = false, bool log_y = false);
  void BarPlot(const std::string& file, const std::string& title, const std::string& y_label,
               const std::vector<std::string>& labels, const std::vector<double>& values,
               const std::vector<double>& errors, bool log_y = false);
  void ScatterPlot(const std::string& file, const std::string& title, const std::string& x_label,
                   const std::string& y_label, const std::vector<PointSet>& sets);
  void HeatMap(const std::string& file, const std::string& title, const std::string& x_label,
               const std::string& y_label, const Eigen::MatrixXd& values);
  // A table as a figure: one row per label, one column per header, each cell's text on a
  // fill coloured by its outcome (strong green, partial amber, weak grey, opposite red;
  // anything else white).
  struct OutcomeCell {
    std::string text, level;
  };
  void OutcomeGrid(const std::string& file, const std::string& title, const std::vector<std::string>& row_labels,
                   const std::vector<std::string>& column_labels, const std::vector<std::vector<OutcomeCell>>& cells);

  // Writes report.md and report.json (with "seconds", the wall time since the notebook
  // started); returns 0 (the exit code).
  int Finish();

 private:
  std::string name_;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  // world_variant of a world: its difficulty preset's name (distinct, subtle, droid-like,
  // custom) where it reports one, else its name.
  static std::string VariantOf(const worlds::World& world);

  uint64_t seed_ = 0;
  bool quick_ = false;
  std::string world_ = studies::StudyWorldOptions{}.world;  // the studies' default world
  nlohmann::json world_flags_ = nlohmann::json::object();  // --preset, --habit-preset as options
  bool world_given_ = false;  // --world, --preset or --habit-preset
  std::string world_variant_ = "distinct";
  std::unique_ptr<ThreadLimit> thread_limit_;  // --threads, held for the notebook's life
  std::filesystem::path out_;
  std::string markdown_;
  nlohmann::json json_;
};

// "%.*g" of v: the figures of a table cell.
std::string Format(double v, int digits = 3);
// "mean +/- std".
std::string FormatMeanStd(double mean, double std, int digits = 3);
// The same from a report's figures: "n/a" for an undefined mean, no "+/-" without a std.
std::string FormatMeanStd(const nlohmann::json& mean, const nlohmann::json& std, int digits = 3);
// The same from typed runs' summary (SeededRuns::Summary): "n/a" for a NaN mean, no
// "+/-" for a NaN std (one seed).
std::string FormatMeanStd(const MeanAndStd& figure, int digits = 3);
// A figure's error bar: its std, 0 where it has none (one seed).
inline double ErrorBar(const MeanAndStd& figure) { return std::isnan(figure.std) ? 0.0 : figure.std; }
// "[low, high]" of a report's interval, "" where there is none.
std::string FormatInterval(const nlohmann::json& interval, int digits = 3);
std::string FormatInterval(const std::optional<Interval>& interval, int digits = 3);

// The notebook's program: parses the command line, writes the title, runs body(nb) and
// Finish(); an exception becomes a one-line error and exit code 1.
int RunNotebook(const char* name, const char* title, void (*body)(Notebook&), int argc, char** argv);

}  // namespace hpn::notebook

// A notebook program: HPN_NOTEBOOK("name", "# Title ...") { ...cells using nb... }
#define HPN_NOTEBOOK(name, title)                                                     \
  static void NotebookBody(::hpn::notebook::Notebook& nb);                            \
  int main(int argc, char** argv) {                                                   \
    return ::hpn::notebook::RunNotebook(name, title, NotebookBody, argc, argv);       \
  }                                                                                   \
  static void NotebookBody(::hpn::notebook::Notebook& nb)

#endif  // HPN_NOTEBOOKS_CPP_NOTEBOOK_H_
