#include "eval/experiments/report.h"

#include <algorithm>
#include <cstdio>
#include <iostream>
#include <sstream>
#include <vector>

#include "eval/experiments/step_cache.h"
#include "nav/core/errors.h"
#include "nav/core/file_io.h"

namespace semnav::eval {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr std::size_t kMaxPlotBytes = std::size_t{64} << 20;

// A table as text cells, rendered to Markdown or HTML.
struct TextTable {
  std::string title;
  std::string note;     // shown above the table in bold (e.g. "not available (...)")
  std::string caption;  // shown above the table in plain text (how to read it)
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
};

std::string Num(const json& j, const char* fmt = "%.3f") {
  if (!j.is_number()) return "—";
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, fmt, j.get<double>());
  return buffer;
}

std::string Pct(const json& j) {
  if (!j.is_number()) return "—";
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%+.1f %%", j.get<double>());
  return buffer;
}

const json& At(const json& j, const std::string& key) {
  static const json kNull;
  return j.is_object() && j.contains(key) ? j[key] : kNull;
}

std::string Str(const json& j) { return j.is_string() ? j.get<std::string>() : std::string(); }

std::string WithStd(const json& cell, const std::string& side) {
  std::string s = Num(At(cell, side));
  if (At(cell, side + "_std").is_number()) s += " ± " + Num(At(cell, side + "_std"));
  return s;
}

TextTable CompareTable(const json& t) {
  TextTable out;
  out.title = Str(At(t, "title"));
  if (At(t, "available") != json(true)) out.note = "not available (" + Str(At(t, "message")) + ")";
  out.header = {"row", "metric", "ours without", "ours with", "ours improvement", "paper without",
                "paper with", "paper improvement"};
  out.caption =
      "Improvement: relative change from without to with selection, positive when with selection is "
      "better: 100 (without - with) / without for errors and drift (lower is better, marked ↓), "
      "100 (with - without) / without for gate precision and recall (higher is better, marked ↑).";
  const auto metric_label = [&t](const std::string& metric) {
    const json& better = At(At(t, "better"), metric);
    if (!better.is_string()) return metric;
    return metric + (better.get<std::string>() == "higher" ? " ↑" : " ↓");
  };
  for (const json& row : At(t, "rows")) {
    const std::string name = Str(At(row, "row"));
    if (row.contains("error")) {
      out.rows.push_back({name, "—", "not available (" + Str(row["error"]) + ")", "", "", "", "", ""});
      // The paper's numbers of this row are still worth showing.
    }
    for (const json& m : At(t, "metrics")) {
      const std::string metric = m.get<std::string>();
      const json& ours = At(At(row, "ours"), metric);
      const json& paper = At(At(row, "paper"), metric);
      if (row.contains("error") && paper.is_null()) continue;
      if (!row.contains("error") && At(ours, "without").is_null() && At(ours, "with").is_null() && paper.is_null()) {
        continue;
      }
      out.rows.push_back({name, metric_label(metric), row.contains("error") ? "—" : WithStd(ours, "without"),
                          row.contains("error") ? "—" : WithStd(ours, "with"), Pct(At(ours, "improvement_pct")),
                          Num(At(paper, "without")), Num(At(paper, "with")), Pct(At(paper, "improvement_pct"))});
    }
  }
  for (const json& row : At(t, "paper_rows")) {
    for (const auto& [metric, paper] : At(row, "paper").items()) {
      out.rows.push_back({Str(At(row, "row")) + " (paper only)", metric_label(metric), "—", "—", "—", Num(At(paper, "without")),
                          Num(At(paper, "with")), Pct(At(paper, "improvement_pct"))});
    }
  }
  return out;
}

TextTable SegmentationTable(const json& t) {
  TextTable out;
  out.title = Str(At(t, "title"));
  if (At(t, "available") != json(true)) out.note = "not available (" + Str(At(t, "message")) + ")";
  out.header = {"row", "metric", "ours [%]", "paper [%]", "ours - paper"};
  for (const json& row : At(t, "rows")) {
    if (row.contains("error")) {
      out.rows.push_back({Str(At(row, "row")), "—", "not available (" + Str(row["error"]) + ")", "", ""});
      continue;
    }
    for (const json& m : At(t, "metrics")) {
      const std::string metric = m.get<std::string>();
      const json& ours = At(At(row, "ours"), metric);
      const json& paper = At(At(row, "paper"), metric);
      if (ours.is_null()) continue;
      out.rows.push_back({Str(At(row, "row")), metric, Num(At(ours, "value"), "%.2f"), Num(At(paper, "value"), "%.2f"),
                          Num(At(ours, "difference"), "%+.2f")});
    }
  }
  for (const json& row : At(t, "paper_rows")) {
    for (const auto& [metric, paper] : At(row, "paper").items()) {
      out.rows.push_back({Str(At(row, "row")) + " (paper only)", metric, "—", Num(At(paper, "value"), "%.2f"), "—"});
    }
  }
  return out;
}

TextTable FeaturesTable(const json& t) {
  TextTable out;
  out.title = Str(At(t, "title"));
  if (At(t, "available") != json(true)) out.note = "not available (" + Str(At(t, "message")) + ")";
  out.header = {"drive", "class / Road kind", "keypoints [%]", "landmarks re-observed [%]"};
  out.caption =
      "Keypoints: share of all keypoints on the class (ground truth at the keypoint); Road kinds: share "
      "of the Road keypoints (shadow_edge needs the drive's sun0). Re-observed: share of the map's "
      "landmarks of the class, visible on the drive, that a keypoint of it matches (with a map only).";
  for (const json& row : At(t, "rows")) {
    const std::string drive = Str(At(row, "row"));
    if (row.contains("error")) {
      out.rows.push_back({drive, "—", "not available (" + Str(row["error"]) + ")", ""});
      continue;
    }
    const json& ours = At(row, "ours");
    for (const json& m : At(t, "metrics")) {
      const std::string metric = m.get<std::string>();
      if (metric.rfind("class.", 0) == 0) {
        const std::string name = metric.substr(6);
        const json& survival = At(ours, "survival." + name);
        if (!At(ours, metric).is_number() && !survival.is_number()) continue;
        out.rows.push_back({drive, name, Num(At(ours, metric), "%.1f"), Num(survival, "%.1f")});
      } else if (metric.rfind("road.", 0) == 0) {
        out.rows.push_back({drive, "Road: " + metric.substr(5), Num(At(ours, metric), "%.1f"), ""});
      }
    }
  }
  return out;
}

std::vector<TextTable> SweepTables(const json& sweep) {
  std::vector<TextTable> out;
  // The policies in the order of the gate's strength (then any other), not alphabetically.
  std::vector<std::string> policies;
  for (const char* p : {"off", "mode", "bayes"}) {
    if (At(sweep, "curves").contains(p)) policies.push_back(p);
  }
  for (const auto& [policy, curve] : At(sweep, "curves").items()) {
    if (std::find(policies.begin(), policies.end(), policy) == policies.end()) policies.push_back(policy);
  }
  for (const std::string& policy : policies) {
    const json& curve = sweep["curves"][policy];
    TextTable t;
    t.title = "Sweep: gate policy " + policy + " (mean ± std [min, max] over seeds and drives)";
    t.header = {"label-error rate", "ATE RMS [m]", "drift [%]", "final error [m]", "gate precision",
                "gate recall", "runs"};
    for (const json& c : curve) {
      const auto cell = [&](const std::string& m) {
        const json& s = At(c, m);
        if (!s.is_object()) return std::string("—");
        std::string text = Num(s["mean"]);
        if (At(s, "std").is_number()) text += " ± " + Num(s["std"]);
        return text + " [" + Num(s["min"]) + ", " + Num(s["max"]) + "]";
      };
      t.rows.push_back({Num(At(c, "label_error_rate"), "%.2f"), cell("ate_rmse_m"), cell("drift_pct"),
                        cell("final_error_m"), cell("gate_precision"), cell("gate_recall"),
                        At(c, "ate_rmse_m").is_object() ? std::to_string(c["ate_rmse_m"]["count"].get<int>()) : "0"});
    }
    out.push_back(t);
  }
  int failed = 0;
  for (const json& p : At(sweep, "points")) failed += p.contains("error") ? 1 : 0;
  if (failed > 0) {
    TextTable t;
    t.title = "Sweep points without numbers";
    t.header = {"drive", "label-error rate", "policy", "seed", "why"};
    for (const json& p : At(sweep, "points")) {
      if (!p.contains("error")) continue;
      t.rows.push_back({Str(p["drive"]), Num(p["label_error_rate"], "%.2f"), Str(p["policy"]),
                        std::to_string(p["seed"].get<std::uint64_t>()), Str(p["error"])});
    }
    out.push_back(t);
  }
  return out;
}

std::vector<TextTable> AllTables(const json& metrics) {
  std::vector<TextTable> out;
  const json& tables = At(metrics, "tables");
  for (const char* name : {"segmentation", "resection", "gps_denied", "odometry", "features"}) {
    if (!tables.contains(name)) continue;
    const std::string table(name);
    out.push_back(table == "segmentation" ? SegmentationTable(tables[name])
                  : table == "features"   ? FeaturesTable(tables[name])
                                          : CompareTable(tables[name]));
  }
  if (metrics.contains("sweep")) {
    for (TextTable& t : SweepTables(metrics["sweep"])) out.push_back(std::move(t));
  }
  TextTable gates;
  gates.title = "Accuracy gates";
  gates.header = {"gate", "threshold", "value", "result"};
  for (const json& g : At(metrics, "gates")) {
    gates.rows.push_back({Str(g["metric"]), (Str(g["op"]) == "max" ? "<= " : ">= ") + Num(g["threshold"], "%.6g"),
                          Num(g["value"], "%.6g"), Str(g["result"])});
  }
  if (gates.rows.empty()) gates.note = "no gates configured";
  out.push_back(gates);
  TextTable steps;
  steps.title = "Steps";
  steps.caption = "frames: the camera frames of the step's drive (whole, also for steps with a stride); frames/s: those over the step's wall time.";
  steps.header = {"step", "status", "wall [s]", "CPU [s]", "frames", "frames/s", "peak RSS [MiB]", "folder", "message"};
  for (const json& s : At(metrics, "steps")) {
    const json& frames = At(s, "frames");
    const double wall = s["wall_s"].get<double>();
    const json rate = frames.is_number() && wall > 0.0 ? json(frames.get<double>() / wall) : json();
    steps.rows.push_back({Str(s["label"]), Str(s["status"]), Num(s["wall_s"], "%.1f"), Num(At(s, "cpu_s"), "%.1f"),
                          Num(frames, "%.0f"), Num(rate, "%.1f"), Num(At(s, "peak_rss_mb"), "%.0f"),
                          fs::path(Str(s["dir"])).filename().string(), Str(At(s, "message"))});
  }
  out.push_back(steps);
  return out;
}

std::string MdCell(std::string s) {
  std::string out;
  for (char c : s) {
    if (c == '|') out += "\\|";
    else if (c == '\n') out += ' ';
    else out += c;
  }
  return out;
}

std::string HtmlEscape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string PlotError(const json& plots) {
  return Str(At(plots, "error"));
}

}  // namespace

std::string Base64(std::string_view bytes) {
  static constexpr char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const auto a = static_cast<unsigned char>(bytes[i]), b = static_cast<unsigned char>(bytes[i + 1]),
               c = static_cast<unsigned char>(bytes[i + 2]);
    out += kAlphabet[a >> 2];
    out += kAlphabet[((a & 3) << 4) | (b >> 4)];
    out += kAlphabet[((b & 15) << 2) | (c >> 6)];
    out += kAlphabet[c & 63];
  }
  if (i + 1 == bytes.size()) {
    const auto a = static_cast<unsigned char>(bytes[i]);
    out += kAlphabet[a >> 2];
    out += kAlphabet[(a & 3) << 4];
    out += "==";
  } else if (i + 2 == bytes.size()) {
    const auto a = static_cast<unsigned char>(bytes[i]), b = static_cast<unsigned char>(bytes[i + 1]);
    out += kAlphabet[a >> 2];
    out += kAlphabet[((a & 3) << 4) | (b >> 4)];
    out += kAlphabet[(b & 15) << 2];
    out += '=';
  }
  return out;
}

json RunPlotScript(const ExperimentOptions& options, const fs::path& out_dir, bool quiet) {
  const fs::path script = options.Resolve(options.plot_script);
  const fs::path plots = out_dir / "plots";
  std::error_code ec;
  fs::remove_all(plots, ec);
  fs::create_directories(plots, ec);
  json result = {{"files", json::array()}, {"errors", json::array()}};
  if (!fs::is_regular_file(script, ec)) {
    result["error"] = "plot script " + script.string() + " not found";
    return result;
  }
  int code = -1;
  try {
    code = RunProcess(options.python, {options.python, script.string(), (out_dir / "metrics.json").string(), plots.string()},
                      plots / "plots.log", plots / "plots.err");
  } catch (const InputError& e) {
    result["error"] = e.what();
    return result;
  }
  json listed;
  try {
    listed = json::parse(ReadFileCapped(plots / "plots.json", kMaxPlotBytes));
  } catch (const std::exception&) {
    result["error"] = "plot script exited " + std::to_string(code) + ": " + LastLineOf(plots / "plots.err");
    if (!quiet) std::cerr << "[run] plots failed: " << result["error"].get<std::string>() << "\n";
    return result;
  }
  if (listed.contains("files") && listed["files"].is_array()) result["files"] = listed["files"];
  if (listed.contains("errors") && listed["errors"].is_array()) result["errors"] = listed["errors"];
  if (code != 0) result["error"] = "plot script exited " + std::to_string(code) + ": " + LastLineOf(plots / "plots.err");
  return result;
}

std::string ReportMarkdown(const json& metrics) {
  std::ostringstream md;
  md << "# Experiment " << Str(At(metrics, "experiment")) << "\n\n";
  if (At(metrics, "config").is_string()) md << "Config: `" << Str(metrics["config"]) << "`\n\n";
  for (const TextTable& t : AllTables(metrics)) {
    md << "## " << t.title << "\n\n";
    if (!t.note.empty()) md << "**" << t.note << "**\n\n";
    if (!t.caption.empty()) md << t.caption << "\n\n";
    if (t.rows.empty()) continue;
    md << "|";
    for (const auto& h : t.header) md << " " << MdCell(h) << " |";
    md << "\n|";
    for (std::size_t i = 0; i < t.header.size(); ++i) md << "---|";
    md << "\n";
    for (const auto& row : t.rows) {
      md << "|";
      for (const auto& c : row) md << " " << MdCell(c) << " |";
      md << "\n";
    }
    md << "\n";
  }
  const json& plots = At(metrics, "plots");
  md << "## Plots\n\n";
  if (!PlotError(plots).empty()) md << "**Plots failed: " << PlotError(plots) << "**\n\n";
  if (At(plots, "note").is_string()) md << Str(plots["note"]) << "\n\n";
  for (const json& f : At(plots, "files")) {
    md << "### " << Str(At(f, "title")) << "\n\n![" << Str(At(f, "name")) << "](plots/" << Str(At(f, "file")) << ")\n\n";
  }
  for (const json& e : At(plots, "errors")) {
    md << "- plot `" << Str(At(e, "name")) << "` failed: " << Str(At(e, "error")) << "\n";
  }
  return md.str();
}

std::string ReportHtml(const json& metrics, const fs::path& out_dir) {
  std::ostringstream h;
  const std::string title = "Experiment " + Str(At(metrics, "experiment"));
  h << "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>" << HtmlEscape(title) << "</title>\n"
    << "<style>body{font-family:sans-serif;margin:2em;max-width:80em}table{border-collapse:collapse;"
       "margin-bottom:1.5em}td,th{border:1px solid #bbb;padding:3px 8px;text-align:right}"
       "td:first-child,th:first-child{text-align:left}.note{color:#a00;font-weight:bold}"
       "img{max-width:100%;border:1px solid #ddd}</style></head><body>\n"
    << "<h1>" << HtmlEscape(title) << "</h1>\n";
  if (At(metrics, "config").is_string()) h << "<p>Config: <code>" << HtmlEscape(Str(metrics["config"])) << "</code></p>\n";
  for (const TextTable& t : AllTables(metrics)) {
    h << "<h2>" << HtmlEscape(t.title) << "</h2>\n";
    if (!t.note.empty()) h << "<p class=\"note\">" << HtmlEscape(t.note) << "</p>\n";
    if (!t.caption.empty()) h << "<p>" << HtmlEscape(t.caption) << "</p>\n";
    if (t.rows.empty()) continue;
    h << "<table><tr>";
    for (const auto& c : t.header) h << "<th>" << HtmlEscape(c) << "</th>";
    h << "</tr>\n";
    for (const auto& row : t.rows) {
      h << "<tr>";
      for (const auto& c : row) h << "<td>" << HtmlEscape(c) << "</td>";
      h << "</tr>\n";
    }
    h << "</table>\n";
  }
  const json& plots = At(metrics, "plots");
  h << "<h2>Plots</h2>\n";
  if (!PlotError(plots).empty()) h << "<p class=\"note\">Plots failed: " << HtmlEscape(PlotError(plots)) << "</p>\n";
  if (At(plots, "note").is_string()) h << "<p>" << HtmlEscape(Str(plots["note"])) << "</p>\n";
  for (const json& f : At(plots, "files")) {
    const fs::path file = out_dir / "plots" / Str(At(f, "file"));
    h << "<h3>" << HtmlEscape(Str(At(f, "title"))) << "</h3>\n";
    try {
      h << "<img alt=\"" << HtmlEscape(Str(At(f, "name"))) << "\" src=\"data:image/png;base64,"
        << Base64(ReadFileCapped(file, kMaxPlotBytes)) << "\">\n";
    } catch (const InputError& e) {
      h << "<p class=\"note\">" << HtmlEscape(e.what()) << "</p>\n";
    }
  }
  for (const json& e : At(plots, "errors")) {
    h << "<p class=\"note\">plot " << HtmlEscape(Str(At(e, "name"))) << " failed: " << HtmlEscape(Str(At(e, "error")))
      << "</p>\n";
  }
  h << "</body></html>\n";
  return h.str();
}

}  // namespace semnav::eval
