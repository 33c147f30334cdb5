// A Google Benchmark main() that also prints, after the run, how many times faster each optimized benchmark
// is than its naive counterpart measured in the same run ("BM_X/naive" against "BM_X/optimized"). The ratios
// go to stderr, so --benchmark_format=json on stdout stays valid JSON.
#pragma once

#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstring>
#include <map>
#include <set>
#include <memory>
#include <string>

namespace ris::bench {

class RatioReporter : public benchmark::BenchmarkReporter {
 public:
  /// Pairs "BM_X/<slow>" with "BM_X/<fast>" (by default "naive" and "optimized").
  explicit RatioReporter(std::unique_ptr<benchmark::BenchmarkReporter> inner, std::string slow = "naive",
                         std::string fast = "optimized")
      : inner_(std::move(inner)), slow_("/" + slow), fast_("/" + fast) {
    inner_->SetOutputStream(&GetOutputStream());
    inner_->SetErrorStream(&GetErrorStream());
  }
  bool ReportContext(const Context& context) override { return inner_->ReportContext(context); }
  void ReportRuns(const std::vector<Run>& runs) override {
    // The mean of the repetitions when there are several (--benchmark_repetitions), else the one run.
    for (const Run& r : runs) {
      if (r.error_occurred) continue;
      const std::string name = r.run_name.str();
      if (r.run_type == Run::RT_Aggregate && r.aggregate_name == "mean") {
        times_[name] = r.GetAdjustedRealTime();
        means_.insert(name);
      } else if (r.run_type == Run::RT_Iteration && !means_.count(name)) {
        times_[name] = r.GetAdjustedRealTime();
      }
    }
    inner_->ReportRuns(runs);
  }
  void Finalize() override {
    inner_->Finalize();
    for (const auto& [name, t] : times_) {
      const auto pos = name.find(fast_);
      if (pos == std::string::npos) continue;
      std::string slow = name;
      slow.replace(pos, fast_.size(), slow_);
      const auto it = times_.find(slow);
      std::string label = name;
      label.erase(pos, fast_.size());
      if (it != times_.end() && t > 0.0)
        std::fprintf(stderr, "ratio %s: %s / %s = %.2f\n", label.c_str(), slow_.c_str() + 1, fast_.c_str() + 1,
                     it->second / t);
    }
  }

 private:
  std::unique_ptr<benchmark::BenchmarkReporter> inner_;
  std::map<std::string, double> times_;
  std::set<std::string> means_;
  std::string slow_, fast_;
};

inline int ratio_main(int argc, char** argv, const std::string& slow = "naive", const std::string& fast = "optimized") {
  bool json = false;
  for (int i = 1; i < argc; ++i) json = json || std::strcmp(argv[i], "--benchmark_format=json") == 0;
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  std::unique_ptr<benchmark::BenchmarkReporter> inner;
  if (json) inner = std::make_unique<benchmark::JSONReporter>();
  else inner = std::make_unique<benchmark::ConsoleReporter>();
  RatioReporter reporter(std::move(inner), slow, fast);
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  return 0;
}

}  // namespace ris::bench
