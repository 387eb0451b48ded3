#pragma once
// The report of `semnav run` / `semnav sweep`: OUT/report.md and a self-contained
// OUT/report.html (plots embedded as base64 PNG) rendered from the metrics.json object, and
// the plots made by scripts/report_plots.py (docs/experiments.md "Report").
//
// Tables show ours beside the paper's numbers and the relative improvement of "with" over
// "without" selection [%], positive when "with" is better whatever the metric's direction
// (RelativeImprovementPct in runner.h: errors and drift lower-is-better, gate precision and
// recall higher-is-better); a table (or row) whose step failed says
// "not available (step failed: <message>)". A failing plot never loses the tables: the
// report names the plot and the error.

#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "eval/experiments/experiment_config.h"

namespace semnav::eval {

/// Runs options.python options.plot_script OUT/metrics.json OUT/plots and returns
/// {"files": [{"name", "title", "file"}], "errors": [{"name", "error"}], "error": "..."} from
/// OUT/plots/plots.json ("error" when the script could not run or wrote no plots.json).
/// Never throws for a failing script.
nlohmann::json RunPlotScript(const ExperimentOptions& options, const std::filesystem::path& out_dir,
                             bool quiet);

/// The Markdown report of a metrics object (tables, gates, steps, plots as relative links).
std::string ReportMarkdown(const nlohmann::json& metrics);

/// The HTML report: the same content, plots read from out_dir and embedded as data: URIs.
std::string ReportHtml(const nlohmann::json& metrics, const std::filesystem::path& out_dir);

/// Standard base64 (RFC 4648, with padding) of bytes.
std::string Base64(std::string_view bytes);

}  // namespace semnav::eval
