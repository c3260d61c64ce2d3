#pragma once
// Writers of the report folder, each a function of the results only: summary.md, results.json,
// tradeoff_<projection>.csv, step_convergence.csv, tradeoff_<projection>.dat (gnuplot data, one
// block per method) and the PNG plots (plots.gp from the checked-in template, run by gnuplot).
#include <filesystem>
#include <optional>
#include <string>

#include "app/report_results.h"

namespace corridor::app {

void writeReportCsv(const std::filesystem::path& dir, const ReportResults& results);
void writeReportJson(const std::filesystem::path& dir, const ReportResults& results);
void writeReportMarkdown(const std::filesystem::path& dir, const ReportResults& results);
// Writes the .dat files and plots.gp, then runs gnuplot in `dir`. Returns a note when it failed.
std::optional<std::string> writeReportPlots(const std::filesystem::path& dir, const ReportResults& results);

// The gnuplot template (app/report_plots.gp.in) with its {{PLACEHOLDERS}} filled from the results.
std::string reportGnuplotScript(const ReportResults& results);

}  // namespace corridor::app
