// corridor findings SESSION --html FILE [--json FILE] [--size N] [--threads N]: the findings report
// of a reading session, headless. Opens the session's scan (the built-in phantom when the session
// names none) through the scene opener, checks that it is the scan the session was read on, finds the
// whole-colon path, and writes the report (ui/reading/findings_report.h) the viewer's Export writes.
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>

#include "app/cli_validators.h"
#include "app/commands.h"
#include "io/scene/scene_source.h"
#include "ui/reading/findings_report.h"
#include "ui/reading/session_file.h"

namespace corridor::app {

void addFindingsCommand(CLI::App& app) {
  struct Options {
    std::string session, html, json;
    int size = 384, threads = 0;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "findings", "Write the findings report of a reading session: HTML with key images, and JSON");
  cmd->add_option("session", o->session, "Reading session (corridor view --session FILE)")->required();
  cmd->add_option("--html", o->html, "The report page; its images are written beside it")->required();
  cmd->add_option("--json", o->json, "The report as JSON (findings, study, bookmarks)");
  cmd->add_option("--size", o->size, "Key image size in pixels (square)")->check(CLI::Range(64, 2048));
  cmd->add_option("--threads", o->threads, "Render threads (0 = all)")->check(threadCount());
  cmd->callback([o] {
    // Where the report goes is checked before the scan is read (seconds to minutes).
    for (const std::string& out : {o->html, o->json}) {
      if (out.empty()) continue;
      const std::filesystem::path dir = std::filesystem::path(out).parent_path();
      std::error_code ec;
      if (!dir.empty() && !std::filesystem::is_directory(dir, ec))
        throw std::runtime_error(out + ": no directory " + dir.string() + " to write the report in");
      if (std::filesystem::is_directory(out, ec)) throw std::runtime_error(out + ": is a directory");
    }
    reading::ReadingSession session;
    reading::loadSession(o->session, session);  // throws "session file 'PATH': reason"
    // The built-in phantom: a session with no scan path, or the phantom's scene name ("phantom colon
    // WxHxD", as the viewer records it) when no file has that name; its dims from the identity.
    std::error_code ec;
    const bool phantom = session.scanPath.empty() || (session.scanPath.rfind("phantom colon ", 0) == 0 &&
                                                      !std::filesystem::exists(session.scanPath, ec));
    SceneRequest request;
    if (!phantom) request.volumePath = session.scanPath;
    request.seriesUid = session.seriesUid;
    if (phantom && session.identity.known()) request.phantom.dims = session.identity.dims;
    request.findPath = false;  // the report finds its own whole-colon path (reportScanOf)
    Scene opened = openScene(request);
    // The session's findings are world mm of one scan: another scan's session is refused.
    const reading::ScanIdentity rendered = reading::scanIdentityOf(*opened.volume);
    const reading::ScanIdentity read =
        reading::scanIdentityOf(opened.unsubtracted ? *opened.unsubtracted : *opened.volume);
    std::string mismatch = reading::scanMismatch(session.identity, read);
    if (!mismatch.empty() && reading::scanMismatch(session.identity, rendered).empty()) mismatch.clear();
    if (mismatch.empty() && !session.seriesUid.empty() && !opened.report.seriesUid.empty() &&
        session.seriesUid != opened.report.seriesUid)
      mismatch = "recorded for DICOM series " + session.seriesUid + ", this scan is series " +
                 opened.report.seriesUid;
    if (!mismatch.empty())
      throw std::runtime_error("session file '" + o->session + "': " + mismatch + "; no report written");
    const std::string name = phantom ? "built-in phantom (" + opened.name + ")" : session.scanPath;
    std::cerr << "corridor: finding the whole-colon path\n";
    const reading::ReportScan scan = reading::reportScanOf(opened.volume, opened.tf, opened.report, name);
    if (scan.colon)
      std::cerr << "corridor: colon path " << std::fixed << std::setprecision(0) << scan.colon->lengthMm
                << " mm, " << scan.colon->landmarks.size() << " landmarks\n";
    else
      std::cerr << "corridor: note: " << name << ": no whole-colon path (" << scan.colonNote << ")\n";
    reading::ReportOptions options;
    options.imageSize = o->size;
    options.threads = o->threads;
    const reading::FindingsReport report =
        reading::writeReportOfSession(session, scan, o->html, o->json, options);
    std::cout << "findings report: " << report.findings.size() << " finding"
              << (report.findings.size() == 1 ? "" : "s") << ", C-RADS " << report.colonic << " ("
              << report.colonicSource << ") -> " << o->html << (o->json.empty() ? "" : ", " + o->json)
              << "\n";
  });
}

}  // namespace corridor::app
