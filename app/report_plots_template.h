#pragma once
// The checked-in gnuplot template app/report_plots.gp.in, compiled in at build time (see
// app/CMakeLists.txt) so the binary needs no installed data file.
namespace corridor::app {

extern const char* const kReportPlotsTemplate;

}  // namespace corridor::app
