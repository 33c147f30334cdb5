// bench_report: the README's speed tables, docs/benchmarks.md and the growth figures, from the JSON the benchmark
// programs wrote (scripts/run bench runs them all, then this).
//
// Usage: bench_report --in out/bench [--readme README.md] [--doc docs/benchmarks.md] [--figures docs/figures]
//   --in DIR       every bench_*.json there, as Google Benchmark writes it with --benchmark_format=json
//                  --benchmark_out=DIR/bench_<program>.json (repetitions: per-repetition entries, run_type
//                  "iteration", and aggregates, run_type "aggregate"); an empty file (no benchmark matched the
//                  filter) is skipped with a note
//   --readme FILE  rewrites the text between the lines <!-- bench:ID --> and <!-- /bench:ID --> with the table
//                  make_blocks() below specifies for ID; everything else is kept byte for byte; a block with no results
//                  (or no specification) is left as it is and named on stderr
//   --doc FILE     every benchmark: mean real and CPU time, real time's range over the repetitions, counters,
//                  and the machine (never its host name)
//   --figures DIR  bench_store_growth.png (time per store command against points and words) and
//                  bench_inference_growth.png (prediction from the points against points, dimension, query words)
// Exit status: 0; 1 for a missing folder, an unreadable or malformed file (named); 2 for a bad command line.
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <regex>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "ris/experiments/plot.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// A missing or bad input: the message names the file. Exit status 1.
struct ReportError : std::runtime_error {
  using std::runtime_error::runtime_error;
};
// A bad command line. Exit status 2.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};
struct HelpRequested {};

void note(const std::string& message) { std::cerr << "bench_report: " << message << '\n'; }

// ---------------------------------------------------------------------------------------------------------------
// Reading Google Benchmark's JSON.

// One repetition (or one aggregate): times in ns per iteration, user counters as written (rates already per second).
struct Run {
  double real_ns = NAN, cpu_ns = NAN;
  std::map<std::string, double> counters;
};

struct Stats {
  double real_ns = NAN, cpu_ns = NAN, min_real_ns = NAN, max_real_ns = NAN;
  std::map<std::string, double> counters;
  std::size_t repetitions = 0;
};

// One benchmark (Google Benchmark's run_name) of one program.
struct Bench {
  std::string name, label, error;
  std::vector<Run> repetitions;  // run_type "iteration"
  std::vector<Run> means;        // run_type "aggregate", aggregate_name "mean"

  // Means over the repetitions (a benchmark registered twice under one name pools both); the "mean" aggregates
  // when the file holds aggregates only. None when every run failed.
  std::optional<Stats> stats() const {
    const std::vector<Run>& runs = repetitions.empty() ? means : repetitions;
    if (runs.empty()) return std::nullopt;
    Stats s;
    s.repetitions = repetitions.size();
    double real = 0, cpu = 0;
    std::map<std::string, std::pair<double, std::size_t>> sums;
    for (const Run& r : runs) {
      real += r.real_ns, cpu += r.cpu_ns;
      for (const auto& [key, value] : r.counters) {
        auto& [sum, n] = sums[key];
        sum += value, ++n;
      }
    }
    s.real_ns = real / double(runs.size());
    s.cpu_ns = cpu / double(runs.size());
    for (const auto& [key, sum_n] : sums) s.counters[key] = sum_n.first / double(sum_n.second);
    if (!repetitions.empty()) {
      s.min_real_ns = s.max_real_ns = repetitions.front().real_ns;
      for (const Run& r : repetitions) s.min_real_ns = std::min(s.min_real_ns, r.real_ns), s.max_real_ns = std::max(s.max_real_ns, r.real_ns);
    }
    return s;
  }
};

// One program's JSON file.
struct BenchFile {
  fs::path path;
  std::string stem;  // "bench_inference"
  bool empty = false;
  json context = json::object();
  std::vector<Bench> benches;  // in the order of the file
  std::map<std::string, std::size_t> index;

  Bench& get(const std::string& name) {
    const auto [it, added] = index.emplace(name, benches.size());
    if (added) benches.push_back(Bench{name, {}, {}, {}, {}});
    return benches[it->second];
  }
  const Bench* find(const std::string& name) const {
    const auto it = index.find(name);
    return it == index.end() ? nullptr : &benches[it->second];
  }
};

// The keys Google Benchmark writes itself (1.7 to 1.9); every other key of an entry is a user counter.
const std::set<std::string, std::less<>> kStandardKeys = {
    "name",        "family_index",     "per_family_instance_index", "run_name",       "run_type",
    "repetitions", "repetition_index", "threads",                   "aggregate_name", "aggregate_unit",
    "error_occurred", "error_message", "skipped",                   "iterations",     "real_time",
    "cpu_time",    "time_unit",        "cpu_coefficient",           "real_coefficient", "big_o",
    "rms",         "label",            "allocs_per_iter",           "max_bytes_used", "total_allocated_bytes",
    "net_heap_growth", "memory_iterations"};

// Google Benchmark writes NaN, Infinity and -Infinity for such numbers, which JSON lacks: null instead (outside
// strings).
std::string sanitize_numbers(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  bool in_string = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_string) {
      out += c;
      if (c == '\\' && i + 1 < text.size()) out += text[++i];
      else if (c == '"') in_string = false;
      continue;
    }
    const auto at = [&](std::string_view word) { return text.compare(i, word.size(), word) == 0; };
    if (c == '"') {
      in_string = true;
      out += c;
    } else if (at("NaN")) {
      out += "null", i += 2;
    } else if (at("-Infinity")) {
      out += "null", i += 8;
    } else if (at("Infinity")) {
      out += "null", i += 7;
    } else {
      out += c;
    }
  }
  return out;
}

double ns_per(const std::string& unit) {
  if (unit == "ns") return 1.0;
  if (unit == "us") return 1e3;
  if (unit == "ms") return 1e6;
  if (unit == "s") return 1e9;
  return NAN;
}

BenchFile read_bench_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ReportError(fmt::format("{}: cannot be read", path.string()));
  std::ostringstream buffer;
  buffer << in.rdbuf();
  if (in.bad()) throw ReportError(fmt::format("{}: cannot be read", path.string()));
  const std::string text = buffer.str();

  BenchFile file;
  file.path = path;
  file.stem = path.stem().string();
  if (text.find_first_not_of(" \t\r\n") == std::string::npos) {
    file.empty = true;
    return file;
  }
  json doc;
  try {
    doc = json::parse(sanitize_numbers(text));
  } catch (const json::exception& e) {
    throw ReportError(fmt::format("{}: not valid JSON: {}", path.string(), e.what()));
  }
  if (!doc.is_object() || !doc.contains("benchmarks") || !doc["benchmarks"].is_array())
    throw ReportError(fmt::format("{}: no \"benchmarks\" array: not the JSON of a Google Benchmark program", path.string()));
  if (doc.contains("context") && doc["context"].is_object()) file.context = doc["context"];
  // The program is the one that wrote the file (its "executable"), whatever the file is called: the tests' smoke
  // runs write bench_X_smoke.json.
  if (file.context.contains("executable") && file.context["executable"].is_string()) {
    const std::string program = fs::path(file.context["executable"].get<std::string>()).filename().string();
    if (!program.empty()) file.stem = program;
  }

  const json& entries = doc["benchmarks"];
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const json& e = entries[i];
    const auto bad = [&](const std::string& what) {
      return ReportError(fmt::format("{}: benchmark entry {}: {}", path.string(), i + 1, what));
    };
    const auto text_of = [&](const char* key) -> std::string {
      if (!e.contains(key)) throw bad(fmt::format("no \"{}\"", key));
      if (!e[key].is_string()) throw bad(fmt::format("\"{}\" is not a string", key));
      return e[key].get<std::string>();
    };
    const auto number_of = [&](const char* key) -> double {
      if (!e.contains(key)) throw bad(fmt::format("no \"{}\"", key));
      if (e[key].is_null()) return NAN;
      if (!e[key].is_number()) throw bad(fmt::format("\"{}\" is not a number", key));
      return e[key].get<double>();
    };
    if (!e.is_object()) throw bad("not an object");
    const std::string name = text_of("name");
    const std::string run_type = e.contains("run_type") ? text_of("run_type") : "iteration";
    if (run_type != "iteration" && run_type != "aggregate") throw bad(fmt::format("\"run_type\" is '{}'", run_type));
    const bool aggregate = run_type == "aggregate";
    const std::string aggregate_name = aggregate ? text_of("aggregate_name") : "";
    std::string run_name;
    if (e.contains("run_name")) {
      run_name = text_of("run_name");
    } else {
      run_name = name;
      const std::string suffix = "_" + aggregate_name;
      if (aggregate && run_name.size() > suffix.size() && run_name.ends_with(suffix))
        run_name.erase(run_name.size() - suffix.size());
    }
    if (e.contains("big_o") || e.contains("rms")) continue;  // complexity fits: not timings
    Bench& bench = file.get(run_name);
    if (e.contains("label") && e["label"].is_string()) bench.label = e["label"].get<std::string>();
    const bool failed = (e.contains("error_occurred") && e["error_occurred"].is_boolean() && e["error_occurred"].get<bool>()) ||
                        (e.contains("skipped") && e["skipped"].is_string() && e["skipped"].get<std::string>() == "error");
    if (failed) {
      bench.error = e.contains("error_message") && e["error_message"].is_string() ? e["error_message"].get<std::string>()
                                                                                   : "failed";
      continue;
    }
    if (e.contains("skipped") && e["skipped"].is_string() && e["skipped"].get<std::string>() != "not_skipped") continue;
    const std::string unit = text_of("time_unit");
    const double scale = ns_per(unit);
    if (std::isnan(scale)) throw bad(fmt::format("unknown \"time_unit\" '{}'", unit));
    Run run;
    run.real_ns = number_of("real_time") * scale;
    run.cpu_ns = number_of("cpu_time") * scale;
    for (const auto& [key, value] : e.items()) {
      if (kStandardKeys.count(key)) continue;
      if (value.is_number()) run.counters[key] = value.get<double>();
      else if (value.is_null()) run.counters[key] = NAN;
    }
    if (!aggregate) bench.repetitions.push_back(std::move(run));
    else if (aggregate_name == "mean") bench.means.push_back(std::move(run));
    // median, stddev, cv and user statistics: recomputed from the repetitions where needed
  }
  return file;
}

struct Results {
  std::vector<BenchFile> files;  // sorted by name

  const BenchFile* file(const std::string& stem) const {
    for (const BenchFile& f : files)
      if (f.stem == stem) return &f;
    return nullptr;
  }
  // The benchmark named `pattern` in one of `sources`, else the first whose name the regular expression `pattern`
  // matches whole.
  const Bench* find(const std::vector<std::string>& sources, const std::string& pattern) const {
    for (const std::string& stem : sources)
      if (const BenchFile* f = file(stem))
        if (const Bench* b = f->find(pattern)) return b;
    std::optional<std::regex> re;
    try {
      re.emplace(pattern);
    } catch (const std::regex_error&) {
      return nullptr;  // not a regular expression: an exact name only
    }
    for (const std::string& stem : sources)
      if (const BenchFile* f = file(stem))
        for (const Bench& b : f->benches)
          if (std::regex_match(b.name, *re)) return &b;
    return nullptr;
  }
};

Results read_results(const fs::path& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    throw ReportError(fmt::format("{}: no such folder (scripts/run bench writes the benchmarks' JSON there)", dir.string()));
  std::vector<fs::path> paths;
  for (const fs::directory_entry& entry : fs::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    if (name.starts_with("bench_") && name.ends_with(".json") && !entry.is_directory()) paths.push_back(entry.path());
  }
  std::sort(paths.begin(), paths.end());
  if (paths.empty()) throw ReportError(fmt::format("{}: no bench_*.json (run scripts/run bench)", dir.string()));
  Results r;
  for (const fs::path& p : paths) {
    r.files.push_back(read_bench_file(p));
    if (r.files.back().empty) note(fmt::format("{}: empty (no benchmark matched the filter?); skipped", p.string()));
  }
  return r;
}

// ---------------------------------------------------------------------------------------------------------------
// Numbers as text.

// |v| rounded to 3 significant digits, and its decimal exponent after rounding.
std::pair<double, int> round3(double v) {
  const double a = std::abs(v);
  int e = int(std::floor(std::log10(a)));
  const double step = std::pow(10.0, e - 2);
  const double r = std::round(a / step) * step;
  if (r >= std::pow(10.0, e + 1)) ++e;  // 999.7 → 1000
  return {r, e};
}

// 3 significant digits, no exponent: 1.62, 84.0, 214, 0.0254, 1230.
std::string sig3(double v) {
  if (!std::isfinite(v)) return "–";
  if (v == 0) return "0";
  const auto [r, e] = round3(v);
  return fmt::format("{}{:.{}f}", v < 0 ? "-" : "", r, std::max(0, 2 - e));
}

struct Unit {
  double scale;
  const char* name;
};
constexpr std::array<Unit, 4> kTimeUnits = {{{1.0, "ns"}, {1e3, "µs"}, {1e6, "ms"}, {1e9, "s"}}};
constexpr std::array<Unit, 5> kPrefixes = {{{1.0, ""}, {1e3, "k"}, {1e6, "M"}, {1e9, "G"}, {1e12, "T"}}};

// The largest unit in which `v` still reads at least 1 (after rounding to 3 digits, under 1000 where possible).
template <std::size_t N>
const Unit& unit_for(double v, const std::array<Unit, N>& units) {
  std::size_t u = 0;
  if (std::isfinite(v) && v != 0)
    while (u + 1 < N && round3(v / units[u].scale).first >= 1000) ++u;
  return units[u];
}

std::string format_time(double ns) {
  if (!std::isfinite(ns)) return "–";
  const Unit& u = unit_for(ns, kTimeUnits);
  return sig3(ns / u.scale) + " " + u.name;
}

std::string format_time_range(double lo, double hi) {
  if (!std::isfinite(lo) || !std::isfinite(hi)) return "–";
  const Unit& u = unit_for(hi, kTimeUnits);
  const std::string a = sig3(lo / u.scale), b = sig3(hi / u.scale);
  return (a == b ? a : a + "–" + b) + " " + u.name;
}

// A rate or a count with an SI prefix: "365 rollouts/s", "3.10 G cells/s", "148 k steps/s", "2.10 G/s".
std::string format_si(double v, const std::string& unit) {
  if (!std::isfinite(v)) return "–";
  const Unit& p = unit_for(v, kPrefixes);
  const std::string number = sig3(v / p.scale), prefix = p.name;
  if (unit.empty()) return prefix.empty() ? number : number + " " + prefix;        // "29.6 k"
  if (unit.front() == '/') return prefix.empty() ? number + unit : number + " " + prefix + unit;  // "365/s", "3.10 G/s"
  return number + " " + (prefix.empty() ? "" : prefix + " ") + unit;               // "3.10 G cells/s"
}

// A counter's value: whole numbers below 10^6 exactly (29640), else 3 digits with a prefix.
std::string format_count(double v, const std::string& unit) {
  if (std::isfinite(v) && v == std::round(v) && std::abs(v) < 1e6)
    return unit.empty() ? fmt::format("{:.0f}", v) : fmt::format("{:.0f} {}", v, unit);
  return format_si(v, unit);
}

std::string markdown_cell(std::string text) {
  std::string out;
  for (const char c : text) {
    if (c == '|') out += "\\|";
    else if (c == '\n' || c == '\r') out += ' ';
    else out += c;
  }
  return out;
}

// ---------------------------------------------------------------------------------------------------------------
// The README's tables: one specification per block ID.

enum class Kind {
  time,     // mean real time
  ratio,    // mean real time of `bench` / that of `over` (naive / ris)
  rate,     // a counter that is a rate, with an SI prefix and `unit`
  counter,  // a counter's value
};

struct Part {
  Kind kind = Kind::time;
  std::string bench, over, counter, unit;
  std::string prefix;  // written before this part when it is not the cell's first
  bool bold = false;
};

Part real(std::string bench) { return {Kind::time, std::move(bench), "", "", "", "", false}; }
Part ratio(std::string slow, std::string fast) { return {Kind::ratio, std::move(slow), std::move(fast), "", "", "", false}; }
Part rate(std::string bench, std::string counter, std::string unit) {
  return {Kind::rate, std::move(bench), "", std::move(counter), std::move(unit), "", false};
}
Part count(std::string bench, std::string counter, std::string unit = "") {
  return {Kind::counter, std::move(bench), "", std::move(counter), std::move(unit), "", false};
}
Part bold(Part p) {
  p.bold = true;
  return p;
}
Part then(std::string prefix, Part p) {
  p.prefix = std::move(prefix);
  return p;
}

struct Cell {
  std::vector<Part> parts;  // none: "–", not a missing result
  std::string note;         // after the value, when there is one: "(target ≤ 3 ms)"
  Cell() = default;
  Cell(Part p, std::string n = "") : parts{std::move(p)}, note(std::move(n)) {}  // NOLINT: implicit on purpose
  Cell(std::vector<Part> ps, std::string n = "") : parts(std::move(ps)), note(std::move(n)) {}
};

struct Row {
  std::string label;
  std::vector<Cell> cells;
};

// A table. Rows and columns without any result are left out (a store size above RIS_BENCH_MAX_POINTS, the
// baseline columns without RIS_BASELINE); the block is left as it is in the README when no cell has a result.
struct Block {
  std::string id;
  std::vector<std::string> sources;  // the programs whose JSON feeds it: "bench_inference"
  std::vector<std::string> headers;  // the label column's first
  std::vector<Row> rows;
};

std::vector<Block> make_blocks() {
  std::vector<Block> blocks;
  const std::string none;

  // The architecture: start-up (bench_startup; the baseline with RIS_BASELINE=<an older ris>).
  blocks.push_back({"startup", {"bench_startup"}, {"command", "ris", "baseline (`RIS_BASELINE`)", "baseline / ris"}, {}});
  for (const auto& [label, name] : {std::pair{"`ris --version`", "BM_Version"}, std::pair{"`ris words`, a two-teaching store", "BM_Words"}}) {
    const std::string ris = std::string(name) + "/ris/real_time", old = std::string(name) + "/baseline/real_time";
    blocks.back().rows.push_back({label, {Cell(bold(real(ris))), Cell(real(old)), Cell(ratio(old, ris))}});
  }

  // Drawing: Object Reconstruction of Figure 7.2's queries (bench_reconstruction).
  blocks.push_back({"reconstruction", {"bench_reconstruction"}, {"query (Figure 7.2)", "thesis GA", "CMA-ES"}, {}});
  const std::array<const char*, 4> queries = {"bottom right", "bottom left", "top right", "top blue"};
  for (std::size_t i = 0; i < queries.size(); ++i)
    blocks.back().rows.push_back(
        {queries[i], {Cell(real(fmt::format("BM_Imagine/ga/{}", i))), Cell(real(fmt::format("BM_Imagine/cmaes/{}", i)))}});
  blocks.back().rows.push_back({"one fitness evaluation (render + measure, 64 px canvas)", {Cell(real("BM_ShapeFitness")), Cell()}});

  // The simulated world (bench_sim).
  blocks.push_back({"sim", {"bench_sim"}, {"measure", "time", "per second"}, {}});
  blocks.back().rows = {
      {"640×480 RGB-D frame (render, read-back, flip, metric depth; EGL)",
       {Cell(real("BM_RenderRgbd640x480/real_time")), Cell(bold(rate("BM_RenderRgbd640x480/real_time", "items_per_second", "frames/s")), "(target ≥ 20)")}},
      {"640×480 RGB-D frame of the realistic world (the same through the sensor model)",
       {Cell(real("BM_RenderRealisticRgbd640x480/real_time")),
        Cell(rate("BM_RenderRealisticRgbd640x480/real_time", "items_per_second", "frames/s"))}},
      {"its tabletop segmentation (smoothed depth, plane, colour outline, features), one thread",
       {Cell(real("BM_SegmentRealisticFrame640x480")), Cell(rate("BM_SegmentRealisticFrame640x480", "items_per_second", "frames/s"))}},
      {"the sensor model alone, 640×480",
       {Cell(real("BM_SensorModel640x480")), Cell(rate("BM_SensorModel640x480", "items_per_second", "frames/s"))}},
      {"hand-eye calibration (90 postures, marker seen, fit), wall time",
       {Cell(real("BM_HandEyeCalibration/iterations:1/real_time")), Cell()}},
      {"physics step, 10 tokens and the arm (raw `mj_step`)",
       {Cell(real("BM_PhysicsStepTokens")), Cell(rate("BM_PhysicsStepTokens", "items_per_second", "steps/s"))}},
      {"100 steps through the robot's controller",
       {Cell(real("BM_ControlledStepsArmAndTokens")), Cell(rate("BM_ControlledStepsArmAndTokens", "items_per_second", "steps/s"))}},
      {"one touch from the home posture (plan, approach, descent, retract), wall time", {Cell(real("BM_TouchAToken")), Cell()}},
  };

  // Actions by their effects: rollouts, evolution, DTW (bench_execution).
  blocks.push_back({"execution", {"bench_execution"}, {"measure", "time", "per second", "reference / ris"}, {}});
  blocks.back().rows = {
      {"Rollouts, ground-truth sensor, as evolved (no contact dynamics), one core",
       {Cell(real("BM_RolloutGroundTruth")), Cell(bold(rate("BM_RolloutGroundTruth", "items_per_second", "rollouts/s"))), Cell()}},
      {"Rollouts, ground-truth sensor, with contact dynamics",
       {Cell(real("BM_RolloutGroundTruthWithContacts")), Cell(rate("BM_RolloutGroundTruthWithContacts", "items_per_second", "rollouts/s")), Cell()}},
      {"Rollouts, camera sensor (160×120 EGL renders, colour segmentation, 40 frames)",
       {Cell(real("BM_RolloutCamera/real_time")), Cell(rate("BM_RolloutCamera/real_time", "items_per_second", "rollouts/s")), Cell()}},
      {"3000-rollout GA evolution, rollouts on every core",
       {Cell(bold(real("BM_Evolve3000Rollouts/iterations:1/real_time")), "(the thesis-era code: ~540 s)"), Cell(), Cell()}},
  };
  const auto dtw_row = [&](std::string label, const std::string& fast, const std::string& slow, std::string note_text, bool strong) {
    Part r = rate(fast, "cells", "cells/s");
    if (strong) r = bold(r);
    return Row{std::move(label), {Cell(real(fast)), Cell(r, std::move(note_text)), slow.empty() ? Cell() : Cell(ratio(slow, fast))}};
  };
  blocks.back().rows.push_back(dtw_row("DTW 500 × 500 (an anti-diagonal wavefront, AVX2 or SSE2 chosen at run time, bit-identical to the reference)",
                                       "BM_Dtw500/optimized", "BM_Dtw500/naive", "(target ≥ 2 G; was 494 M)", true));
  blocks.back().rows.push_back(dtw_row("DTW 100 × 100", "BM_Dtw100/optimized", "BM_Dtw100/naive", none, false));
  blocks.back().rows.push_back(dtw_row("DTW 50 × 50", "BM_Dtw50/optimized", "BM_Dtw50/naive", none, false));
  blocks.back().rows.push_back(dtw_row("DTW 500 × 500, a 0.1 band", "BM_Dtw500Band0.1/optimized", "BM_Dtw500Band0.1/naive", none, false));
  blocks.back().rows.push_back(dtw_row("DTW 500 × 500, the SSE2 path alone", "BM_Dtw500Isa/baseline", "BM_Dtw500/naive", none, false));
  blocks.back().rows.push_back(dtw_row("DTW 500 × 500, the AVX2 path alone", "BM_Dtw500Isa/avx2", "BM_Dtw500/naive", none, false));
  blocks.back().rows.push_back(dtw_row("joint DTW, 3 features, 500 × 500", "BM_DtwJoint500/optimized", "BM_DtwJoint500/naive", none, false));
  blocks.back().rows.push_back(dtw_row("DTW, the full-matrix reference, 500 × 500", "BM_Dtw500/naive", none, none, false));

  // Computer Vision: 2D, one 640×480 frame (bench_vision_image).
  // Three frames: flat colours, the same with noise σ = 3, and smarties.png scaled to 640×480.
  blocks.push_back({"vision_image", {"bench_vision_image"}, {"frame, method", "ris", "naive", "naive / ris"}, {}});
  const std::array<std::pair<const char*, const char*>, 3> frames = {
      {{"six flat objects", "BM_Image640x480_"}, {"the same, noise σ = 3", "BM_Image640x480_noisy_"},
       {"smarties.png", "BM_Smarties640x480_"}}};
  for (const auto& [frame, prefix] : frames) {
    for (const std::string m : {"rgb", "hsv", "canny"}) {
      const std::string fast = prefix + m + "/optimized", slow = prefix + m + "/naive";
      blocks.back().rows.push_back({std::string(frame) + ", " + m,
                                    {Cell(bold(real(fast)), "(target ≤ 3 ms)"), Cell(real(slow)), Cell(ratio(slow, fast))}});
    }
  }

  // Computer Vision: 3D, one 307,200-point frame (bench_vision_cloud).
  blocks.push_back({"vision_cloud", {"bench_vision_cloud"}, {"pipeline", "ris", "naive", "naive / ris"}, {}});
  blocks.back().rows = {
      {"without meshes",
       {Cell(bold(real("BM_Cloud307k/optimized/mesh:0")), "(target ≤ 50 ms; thesis 10 s)"), Cell(real("BM_Cloud307k/naive/mesh:0")),
        Cell(ratio("BM_Cloud307k/naive/mesh:0", "BM_Cloud307k/optimized/mesh:0"))}},
      {"with a mesh per object",
       {Cell(real("BM_Cloud307k/optimized/mesh:1")), Cell(real("BM_Cloud307k/naive/mesh:1")),
        Cell(ratio("BM_Cloud307k/naive/mesh:1", "BM_Cloud307k/optimized/mesh:1"))}},
  };

  // Prediction speed: 100 words × 100 points, n = 22, 3 query words (bench_inference).
  blocks.push_back({"inference", {"bench_inference"}, {"predictor", "cached per-word models", "computing the models from the points"}, {}});
  blocks.back().rows = {
      {"basic", {Cell(bold(real("BM_Basic_Cached/100/22/3")), "(target ≤ 5 µs)"), Cell(bold(real("BM_Basic_Uncached/100/22/3")), "(target ≤ 50 µs)")}},
      {"enhanced", {Cell(real("BM_Enhanced_Cached/100/22/3")), Cell(real("BM_Enhanced_Uncached/100/22/3"), "(single-linkage clustering of every query word)")}},
      {"contextual", {Cell(real("BM_Contextual_Cached/100/22/3")), Cell(real("BM_Contextual_Uncached/100/22/3"))}},
  };
  // How the from-scratch time grows: one of points per word, dimension, query words varied around 100 / 22 / 3.
  const auto scaling = [&](std::string id, std::string header, const std::vector<int>& values, auto args) {
    Block b{std::move(id), {"bench_inference"}, {std::move(header)}, {}};
    for (const int v : values) b.headers.push_back(std::to_string(v));
    for (const auto& [label, name] : {std::pair{"basic", "Basic"}, std::pair{"contextual", "Contextual"}}) {
      Row row{label, {}};
      for (const int v : values) row.cells.emplace_back(real(fmt::format("BM_Scaling_{}_Uncached/{}", name, args(v))));
      b.rows.push_back(std::move(row));
    }
    return b;
  };
  blocks.push_back(scaling("inference_points", "points per word", {10, 30, 100, 300, 1000}, [](int p) { return fmt::format("{}/22/3", p); }));
  blocks.push_back(scaling("inference_dimension", "dimension n", {2, 5, 11, 22, 44}, [](int n) { return fmt::format("100/{}/3", n); }));
  blocks.push_back(scaling("inference_query", "query words q", {1, 2, 3, 4, 8}, [](int q) { return fmt::format("100/22/{}", q); }));
  blocks.push_back({"recognition", {"bench_inference"}, {"measure", "time"},
                    {{"recognition of a 20-object scene (after a cached contextual prediction)", {Cell(real("BM_Recognize20"))}}}});

  // The knowledge store at scale (bench_store; sizes up to RIS_BENCH_MAX_POINTS).
  blocks.push_back({"store", {"bench_store"}, {"P points, W words", "`ris words`", "`ris predict` of 3 words (contextual)", "`ris teach`"}, {}});
  const auto store_row = [](std::string label, long points, int words, bool headline) {
    const auto name = [&](const char* command) { return fmt::format("BM_Store{}/points:{}/words:{}", command, points, words); };
    if (!headline) return Row{std::move(label), {Cell(real(name("Words"))), Cell(real(name("Predict"))), Cell(real(name("Teach")))}};
    return Row{std::move(label),
               {Cell(bold(real(name("Words"))), "(target ≤ 100 ms)"),
                Cell({bold(real(name("Predict"))), then(", ", count(name("Predict"), "pushes_read", "pushes read"))}, "(target ≤ 300 ms)"),
                Cell(bold(real(name("Teach"))), "(target ≤ 50 ms)")}};
  };
  blocks.back().rows = {
      store_row("10³, 10", 1000, 10, false),
      store_row("10⁴, 10 (1.1 MB: SQLite's integrity check on open)", 10000, 10, false),
      store_row("10⁵, 100", 100000, 100, false),
      store_row("10⁶, 100 (10⁴ points per word)", 1000000, 100, true),
      store_row("10⁶, 10⁴", 1000000, 10000, false),
      store_row("10⁷, 10³", 10000000, 1000, false),
  };
  blocks.push_back({"store_import", {"bench_store"}, {"measure", "time", "per second"},
                    {{"`ris import` of 10⁵ pushes into a new store (one transaction, `synchronous=FULL`)",
                      {Cell(real("BM_StoreImport/pushes:100000")),
                       Cell(rate("BM_StoreImport/pushes:100000", "items_per_second", "pushes/s"), "(target 200 k)")}}}});
  blocks.push_back({"single_linkage", {"bench_inference"}, {"single linkage, points per word", "n = 3", "n = 8", "n = 15"}, {}});
  for (const auto& [label, points] : {std::pair{"10³", 1000}, std::pair{"10⁴", 10000}, std::pair{"10⁵", 100000}}) {
    Row row{label, {}};
    for (const int n : {3, 8, 15}) row.cells.emplace_back(real(fmt::format("BM_SingleLinkage/points:{}/n:{}", points, n)));
    blocks.back().rows.push_back(std::move(row));
  }

  // The Token Test: one command as text (bench_robot), speech (bench_speech).
  blocks.push_back({"robot", {"bench_robot"}, {"measure", "time"},
                    {{"one command as text, \"touch the small black circle and the large yellow square\" (perceive the 20 tokens, "
                      "predict, recognize, two touches, back home)",
                      {Cell(real("BM_TokenTestCommand/real_time"))}},
                     {"perceiving alone (render, depth segmentation, features)", {Cell(real("BM_PerceiveTwentyTokens/real_time"))}}}});
  blocks.push_back({"speech", {"bench_speech"}, {"measure", "time", "real-time factor"},
                    {{"recognizing a spoken command (PocketSphinx, the generated grammar)",
                      {Cell(real("BM_RecognizeCommand")), Cell(bold(count("BM_RecognizeCommand", "rtf")), "(target ≤ 0.05)")}},
                     {"synthesizing it (espeak-ng)", {Cell(real("BM_SynthesizeCommand")), Cell()}}}});
  return blocks;
}

// A part's text, or none when its benchmarks have no result (their names go to `missing`).
std::optional<std::string> render_part(const Part& p, const Block& block, const Results& results, std::set<std::string>& missing) {
  const auto stats_of = [&](const std::string& name) -> std::optional<Stats> {
    const Bench* b = results.find(block.sources, name);
    std::optional<Stats> s = b ? b->stats() : std::nullopt;
    if (!s) missing.insert(b && !b->error.empty() ? fmt::format("{} (error: {})", name, b->error) : name);
    return s;
  };
  const std::optional<Stats> s = stats_of(p.bench);
  std::optional<std::string> text;
  switch (p.kind) {
    case Kind::time:
      if (s) text = format_time(s->real_ns);
      break;
    case Kind::ratio: {
      const std::optional<Stats> o = stats_of(p.over);
      if (s && o) text = sig3(s->real_ns / o->real_ns);
      break;
    }
    case Kind::rate:
    case Kind::counter: {
      if (!s) break;
      const auto it = s->counters.find(p.counter);
      if (it == s->counters.end()) {
        missing.insert(fmt::format("{} (counter {})", p.bench, p.counter));
        break;
      }
      text = p.kind == Kind::rate ? format_si(it->second, p.unit) : format_count(it->second, p.unit);
      break;
    }
  }
  if (text && p.bold && *text != "–") text = "**" + *text + "**";
  return text;
}

// The block's table, or none when no cell has a result.
std::optional<std::vector<std::string>> render_block(const Block& block, const Results& results, std::set<std::string>& missing) {
  const std::size_t columns = block.headers.size();
  std::vector<std::vector<std::string>> table;
  std::vector<bool> column_used(columns, false);
  for (const Row& row : block.rows) {
    std::vector<std::string> cells{row.label};
    bool row_used = false;
    for (std::size_t c = 0; c + 1 < columns; ++c) {
      const Cell* cell = c < row.cells.size() ? &row.cells[c] : nullptr;
      std::string text;
      bool found = false;
      if (cell)
        for (std::size_t k = 0; k < cell->parts.size(); ++k) {
          const std::optional<std::string> part = render_part(cell->parts[k], block, results, missing);
          found = found || part.has_value();
          if (k > 0) text += cell->parts[k].prefix;
          text += part.value_or("–");
        }
      if (!found) text = "–";
      else if (!cell->note.empty()) text += " " + cell->note;
      if (found) row_used = true, column_used[c + 1] = true;
      cells.push_back(std::move(text));
    }
    if (row_used) table.push_back(std::move(cells));
  }
  if (table.empty()) return std::nullopt;
  column_used[0] = true;
  const auto line_of = [&](const std::vector<std::string>& cells) {
    std::string line = "|";
    for (std::size_t c = 0; c < columns; ++c)
      if (column_used[c]) line += " " + markdown_cell(cells[c]) + " |";
    return line;
  };
  std::vector<std::string> lines{line_of(block.headers), "|"};
  for (std::size_t c = 0; c < columns; ++c)
    if (column_used[c]) lines[1] += "---|";
  for (const auto& cells : table) lines.push_back(line_of(cells));
  return lines;
}

// ---------------------------------------------------------------------------------------------------------------
// Writing files.

void write_atomically(const fs::path& path, const std::string& text) {
  const fs::path tmp = path.parent_path() / fmt::format("{}.tmp{}", path.filename().string(), ::getpid());
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw ReportError(fmt::format("{}: cannot be written", tmp.string()));
    out.write(text.data(), std::streamsize(text.size()));
    out.flush();
    if (!out) {
      std::error_code ec;
      fs::remove(tmp, ec);
      throw ReportError(fmt::format("{}: cannot be written", tmp.string()));
    }
  }
  std::error_code ec;
  if (fs::exists(path, ec)) fs::permissions(tmp, fs::status(path).permissions(), ec);
  fs::rename(tmp, path, ec);
  if (ec) {
    std::error_code ignored;
    fs::remove(tmp, ignored);
    throw ReportError(fmt::format("{}: cannot be replaced: {}", path.string(), ec.message()));
  }
}

void make_parent(const fs::path& path) {
  if (!path.parent_path().empty()) fs::create_directories(path.parent_path());
}

std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ReportError(fmt::format("{}: cannot be read", path.string()));
  std::ostringstream buffer;
  buffer << in.rdbuf();
  if (in.bad()) throw ReportError(fmt::format("{}: cannot be read", path.string()));
  return buffer.str();
}

// Rewrites the blocks of the README; the number of blocks rewritten.
int update_readme(const fs::path& path, const std::vector<Block>& blocks, const Results& results) {
  const std::string text = read_text(path);
  std::vector<std::string> lines;  // each with its line end
  for (std::size_t at = 0; at < text.size();) {
    const std::size_t nl = text.find('\n', at);
    const std::size_t end = nl == std::string::npos ? text.size() : nl + 1;
    lines.push_back(text.substr(at, end - at));
    at = end;
  }
  const auto bare = [](const std::string& line) {
    std::string s = line;
    while (!s.empty() && (s.back() == '\n' || s.back() == '\r')) s.pop_back();
    return s;
  };
  static const std::regex open_re(R"(^([ \t]*)<!-- bench:([A-Za-z0-9_.-]+) -->[ \t]*$)");
  static const std::regex close_re(R"(^[ \t]*<!-- /bench:([A-Za-z0-9_.-]+) -->[ \t]*$)");
  std::map<std::string, const Block*> by_id;
  for (const Block& b : blocks) by_id[b.id] = &b;

  std::string out;
  std::set<std::string> seen;
  int rewritten = 0;
  for (std::size_t i = 0; i < lines.size();) {
    const std::string line = bare(lines[i]);
    std::smatch m;
    if (std::regex_match(line, m, close_re)) {
      note(fmt::format("{}:{}: <!-- /bench:{} --> closes no block; left as it is", path.string(), i + 1, m[1].str()));
      out += lines[i++];
      continue;
    }
    if (!std::regex_match(line, m, open_re)) {
      out += lines[i++];
      continue;
    }
    const std::string indent = m[1].str(), id = m[2].str();
    std::size_t close = i + 1;
    for (std::smatch c; close < lines.size(); ++close) {
      const std::string candidate = bare(lines[close]);
      if (std::regex_match(candidate, c, close_re) && c[1].str() == id) break;
      if (std::regex_match(candidate, c, open_re)) {
        close = lines.size();  // another block opens first
        break;
      }
    }
    if (close >= lines.size()) {
      note(fmt::format("{}:{}: <!-- bench:{} --> has no <!-- /bench:{} --> after it; left as it is", path.string(), i + 1, id, id));
      out += lines[i++];
      continue;
    }
    seen.insert(id);
    std::optional<std::vector<std::string>> table;
    const auto spec = by_id.find(id);
    if (spec == by_id.end()) {
      note(fmt::format("{}: block '{}' has no table in bench_report (bench/report.cpp); left as it is", path.string(), id));
    } else {
      std::set<std::string> missing;
      table = render_block(*spec->second, results, missing);
      if (!table)
        note(fmt::format("{}: block '{}': no results for it in {}; left as it is", path.string(), id, fmt::join(spec->second->sources, ", ")));
      else
        for (const std::string& name : missing) note(fmt::format("{}: block '{}': no result for {}", path.string(), id, name));
    }
    out += lines[i];
    if (table) {
      const std::string eol = lines[i].ends_with("\r\n") ? "\r\n" : "\n";
      out += eol;
      for (const std::string& l : *table) out += indent + l + eol;
      out += eol;
      ++rewritten;
    } else {
      for (std::size_t k = i + 1; k < close; ++k) out += lines[k];
    }
    out += lines[close];
    i = close + 1;
  }
  for (const Block& b : blocks)
    if (!seen.count(b.id)) note(fmt::format("{}: no block '{}' (<!-- bench:{} --> … <!-- /bench:{} -->)", path.string(), b.id, b.id, b.id));
  if (out != text) write_atomically(path, out);
  return rewritten;
}

std::string context_text(const json& context, const char* key) {
  if (!context.contains(key)) return "";
  const json& v = context[key];
  if (v.is_string()) return v.get<std::string>();
  if (v.is_boolean()) return v.get<bool>() ? "yes" : "no";
  if (v.is_number()) return v.dump();
  return "";
}

void write_doc(const fs::path& path, const fs::path& in, const Results& results) {
  std::string md;
  md += "# Benchmarks\n\n";
  md += fmt::format(
      "Written by `bench_report` (bench/report.cpp) from the Google Benchmark JSON in `{}` (`scripts/run bench`); do not "
      "edit it by hand. Per benchmark: the mean over the repetitions of the real (wall) and CPU time per iteration, "
      "the lowest and highest repetition's real time, and the user counters' means over the repetitions (rates are "
      "per second). The README's speed tables are drawn from these.\n\n",
      in.string());

  // The machine: the context of every file (never its host name or paths).
  md += "## Machine\n\n| | |\n|---|---|\n";
  for (const auto& [key, label] : {std::pair{"num_cpus", "CPUs"}, std::pair{"mhz_per_cpu", "MHz per CPU"},
                                   std::pair{"cpu_scaling_enabled", "CPU frequency scaling"},
                                   std::pair{"library_build_type", "Google Benchmark library build"}}) {
    std::set<std::string> values;
    for (const BenchFile& f : results.files)
      if (!f.empty)
        if (std::string v = context_text(f.context, key); !v.empty()) values.insert(v);
    md += fmt::format("| {} | {} |\n", label, values.empty() ? "–" : markdown_cell(fmt::format("{}", fmt::join(values, ", "))));
  }
  md += "\n";

  for (const BenchFile& f : results.files) {
    md += fmt::format("## {}\n\n", f.stem);
    if (f.empty) {
      md += "No results (the file is empty: no benchmark matched the filter).\n\n";
      continue;
    }
    std::string load;
    if (f.context.contains("load_avg") && f.context["load_avg"].is_array()) {
      std::vector<std::string> v;
      for (const json& x : f.context["load_avg"])
        if (x.is_number()) v.push_back(fmt::format("{:.2f}", x.get<double>()));
      if (!v.empty()) load = fmt::format("; load average at the start {}", fmt::join(v, ", "));
    }
    const std::string date = context_text(f.context, "date");
    md += fmt::format("Run {}{}.\n\n", date.empty() ? "at an unknown date" : "on " + date, load);
    md += "| benchmark | mean real time | mean CPU time | real time, min–max over repetitions | repetitions | counters |\n";
    md += "|---|---|---|---|---|---|\n";
    for (const Bench& b : f.benches) {
      const std::string name = markdown_cell("`" + b.name + "`" + (b.label.empty() ? "" : " (" + b.label + ")"));
      const std::optional<Stats> s = b.stats();
      if (!s) {
        md += fmt::format("| {} | error: {} | | | | |\n", name, markdown_cell(b.error.empty() ? "no result" : b.error));
        continue;
      }
      std::vector<std::string> counters;
      for (const auto& [key, value] : s->counters)
        counters.push_back(key + " = " + (key.ends_with("_per_second") ? format_si(value, "/s") : format_count(value, "")));
      md += fmt::format("| {} | {} | {} | {} | {} | {} |\n", name, format_time(s->real_ns), format_time(s->cpu_ns),
                        std::isfinite(s->min_real_ns) ? format_time_range(s->min_real_ns, s->max_real_ns) : "–",
                        s->repetitions == 0 ? "aggregates only" : std::to_string(s->repetitions),
                        markdown_cell(fmt::format("{}", fmt::join(counters, ", "))) + (b.error.empty() ? "" : " (a run failed: " + markdown_cell(b.error) + ")"));
    }
    md += "\n";
  }
  make_parent(path);
  write_atomically(path, md);
}

// ---------------------------------------------------------------------------------------------------------------
// Figures.

const cv::Scalar kBlue(200, 90, 20), kRed(40, 40, 210), kGreen(40, 150, 40);

void write_png(const fs::path& path, const cv::Mat& image) {
  const fs::path tmp = path.parent_path() / fmt::format("{}.tmp{}.png", path.stem().string(), ::getpid());
  if (!cv::imwrite(tmp.string(), image)) throw ReportError(fmt::format("{}: cannot be written", tmp.string()));
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) {
    std::error_code ignored;
    fs::remove(tmp, ignored);
    throw ReportError(fmt::format("{}: cannot be replaced: {}", path.string(), ec.message()));
  }
}

// Time per store command (ms) against the points (at each size its fewest words), and against the words at the size
// measured with the most word counts. False when bench_store has no results.
// One line per group of `groups`: its points that `keep` accepts, in the order of `x_of`, at (log10 x or x,
// log10 y_of). Both growth figures draw their panels with it.
template <class P, std::size_t N, class Keep, class X, class Y>
std::vector<ris::experiments::Series> growth_series(const std::array<std::vector<P>, N>& groups,
                                                     const std::array<cv::Scalar, N>& colours,
                                                     const std::array<const char*, N>& labels, Keep keep, X x_of,
                                                     Y y_of, bool log_x) {
  std::vector<ris::experiments::Series> series;
  for (std::size_t k = 0; k < N; ++k) {
    ris::experiments::Series s;
    s.bgr = colours[k], s.thickness = 2, s.label = labels[k], s.markers = true;
    std::vector<P> points;
    for (const P& p : groups[k])
      if (keep(p)) points.push_back(p);
    std::sort(points.begin(), points.end(), [&](const P& a, const P& b) { return x_of(a) < x_of(b); });
    for (const P& p : points) s.x.push_back(log_x ? std::log10(x_of(p)) : x_of(p)), s.y.push_back(std::log10(y_of(p)));
    series.push_back(std::move(s));
  }
  return series;
}

bool draw_store_growth(const Results& results, const fs::path& path) {
  const BenchFile* f = results.file("bench_store");
  if (!f) return false;
  struct Point {
    long points, words;
    double ms;
  };
  const std::array<const char*, 3> commands = {"Words", "Predict", "Teach"};
  const std::array<const char*, 3> labels = {"ris words", "ris predict (3 words)", "ris teach"};
  const std::array<cv::Scalar, 3> colours = {kBlue, kRed, kGreen};
  std::array<std::vector<Point>, 3> by_command;
  static const std::regex re(R"(BM_Store(Words|Predict|Teach)/points:(\d+)/words:(\d+))");
  std::map<long, std::set<long>> words_at;
  for (const Bench& b : f->benches) {
    std::smatch m;
    if (!std::regex_match(b.name, m, re)) continue;
    const std::optional<Stats> s = b.stats();
    if (!s || !(s->real_ns > 0)) continue;
    const std::size_t c = std::size_t(std::find(commands.begin(), commands.end(), m[1].str()) - commands.begin());
    const Point p{std::stol(m[2].str()), std::stol(m[3].str()), s->real_ns / 1e6};
    by_command[c].push_back(p);
    words_at[p.points].insert(p.words);
  }
  if (words_at.empty()) return false;

  const auto series_of = [&](auto keep, auto x_of) {
    return growth_series(by_command, colours, labels, keep, x_of, [](const Point& p) { return p.ms; }, true);
  };
  std::vector<cv::Mat> panels;
  panels.push_back(ris::experiments::line_plot(
      series_of([&](const Point& p) { return p.words == *words_at[p.points].begin(); }, [](const Point& p) { return double(p.points); }),
      {"store: ms per command vs points (log10 axes)", "log10 points", "log ms"}, 480, 320));
  // The size measured with the most word counts (the largest among equals), when it has two or more.
  long at = -1;
  std::size_t most = 1;
  for (const auto& [points, words] : words_at)
    if (words.size() >= most && words.size() > 1) at = points, most = words.size();
  if (at > 0)
    panels.push_back(ris::experiments::line_plot(
        series_of([&](const Point& p) { return p.points == at; }, [](const Point& p) { return double(p.words); }),
        {fmt::format("store of 10^{:.2g} points: ms vs words", std::log10(double(at))), "log10 words", "log ms"}, 480, 320));
  write_png(path, panels.size() == 1 ? panels.front() : ris::experiments::hstack(panels));
  return true;
}

// Prediction from the points (µs, basic and contextual) against points per word, dimension and query words, each
// varied around 100 / 22 / 3. False when bench_inference has no scaling results.
bool draw_inference_growth(const Results& results, const fs::path& path) {
  const BenchFile* f = results.file("bench_inference");
  if (!f) return false;
  struct Point {
    int points, n, q;
    double us;
  };
  std::array<std::vector<Point>, 2> by_predictor;
  static const std::regex re(R"(BM_Scaling_(Basic|Contextual)_Uncached/(\d+)/(\d+)/(\d+))");
  bool any = false;
  for (const Bench& b : f->benches) {
    std::smatch m;
    if (!std::regex_match(b.name, m, re)) continue;
    const std::optional<Stats> s = b.stats();
    if (!s || !(s->real_ns > 0)) continue;
    by_predictor[m[1].str() == "Basic" ? 0 : 1].push_back({std::stoi(m[2].str()), std::stoi(m[3].str()), std::stoi(m[4].str()), s->real_ns / 1e3});
    any = true;
  }
  if (!any) return false;
  const std::array<const char*, 2> labels = {"basic", "contextual"};
  const std::array<cv::Scalar, 2> colours = {kBlue, kRed};
  const auto panel = [&](auto keep, auto x_of, bool log_x, ris::experiments::PlotLabels text) {
    const auto series =
        growth_series(by_predictor, colours, labels, keep, x_of, [](const Point& p) { return p.us; }, log_x);
    return ris::experiments::line_plot(series, text, 400, 300);
  };
  const cv::Mat image = ris::experiments::hstack({
      panel([](const Point& p) { return p.n == 22 && p.q == 3; }, [](const Point& p) { return double(p.points); }, true,
            {"vs points per word (n 22, q 3)", "log10 points per word", "log us"}),
      panel([](const Point& p) { return p.points == 100 && p.q == 3; }, [](const Point& p) { return double(p.n); }, true,
            {"vs dimension (100 points, q 3)", "log10 n", "log us"}),
      panel([](const Point& p) { return p.points == 100 && p.n == 22; }, [](const Point& p) { return double(p.q); }, false,
            {"vs query words (100 points, n 22)", "q", "log us"}),
  });
  write_png(path, image);
  return true;
}

// ---------------------------------------------------------------------------------------------------------------

struct Options {
  fs::path in, readme, doc, figures;
};

constexpr const char* kUsage =
    "usage: bench_report --in DIR [--readme README.md] [--doc docs/benchmarks.md] [--figures docs/figures]\n"
    "  reads DIR/bench_*.json (Google Benchmark's --benchmark_format=json output); rewrites the README's\n"
    "  <!-- bench:ID --> blocks, writes the document of every benchmark and the growth figures\n";

Options parse_options(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "-h" || arg == "--help") throw HelpRequested{};
    std::string key = arg, value;
    bool inline_value = false;
    if (const std::size_t eq = arg.find('='); arg.starts_with("--") && eq != std::string::npos)
      key = arg.substr(0, eq), value = arg.substr(eq + 1), inline_value = true;
    fs::path* target = key == "--in" ? &o.in : key == "--readme" ? &o.readme : key == "--doc" ? &o.doc : key == "--figures" ? &o.figures : nullptr;
    if (!target) throw UsageError(fmt::format("unknown argument '{}'", arg));
    if (!inline_value) {
      if (i + 1 >= argc) throw UsageError(fmt::format("{} needs a value", key));
      value = argv[++i];
    }
    if (value.empty()) throw UsageError(fmt::format("{} is empty", key));
    *target = value;
  }
  if (o.in.empty()) throw UsageError("--in DIR is missing");
  return o;
}

int run(const Options& o) {
  const Results results = read_results(o.in);
  std::size_t benches = 0;
  for (const BenchFile& f : results.files) benches += f.benches.size();
  std::cout << fmt::format("bench_report: {} files, {} benchmarks from {}\n", results.files.size(), benches, o.in.string());
  if (!o.doc.empty()) {
    write_doc(o.doc, o.in, results);
    std::cout << fmt::format("bench_report: wrote {}\n", o.doc.string());
  }
  if (!o.figures.empty()) {
    fs::create_directories(o.figures);
    for (const auto& [file, draw] : {std::pair{"bench_store_growth.png", &draw_store_growth}, std::pair{"bench_inference_growth.png", &draw_inference_growth}}) {
      if (draw(results, o.figures / file)) std::cout << fmt::format("bench_report: wrote {}\n", (o.figures / file).string());
      else note(fmt::format("{}: no results to draw it from; not written", (o.figures / file).string()));
    }
  }
  if (!o.readme.empty()) {
    std::error_code ec;
    if (!fs::is_regular_file(o.readme, ec)) throw ReportError(fmt::format("{}: no such file", o.readme.string()));
    const int n = update_readme(o.readme, make_blocks(), results);
    std::cout << fmt::format("bench_report: {} blocks of {} rewritten\n", n, o.readme.string());
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(parse_options(argc, argv));
  } catch (const HelpRequested&) {
    std::cout << kUsage;
    return 0;
  } catch (const UsageError& e) {
    std::cerr << "bench_report: " << e.what() << '\n' << kUsage;
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "bench_report: " << e.what() << '\n';
    return 1;
  } catch (...) {
    std::cerr << "bench_report: an unknown error\n";
    return 1;
  }
}
