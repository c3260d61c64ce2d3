#pragma once
// The reading's session: the file given with --session (read at start, checked against the scan
// when it is on screen, written by Save without overwriting edits made on disk), the autosave of the
// scan (written off the UI thread, offered when it holds work the session does not), the findings
// export, and the questions the reader answers (another scan's session, an autosave found, a file
// changed on disk, quitting with unsaved work). Unsaved findings are never dropped silently.
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "io/durable_file.h"
#include "renderer/volume.h"
#include "ui/reading/coverage_tracker.h"
#include "ui/reading/findings_report.h"
#include "ui/reading/reading_session.h"
#include "ui/reading/session_file.h"

namespace corridor::ui {

class SessionKeeper {
 public:
  // Reads `sessionPath` when it exists (throws one line when it is refused). autosavePath: "" none;
  // ending in '/': a folder, the file in it named for the scan; else this very file. canAsk: the
  // reader can answer questions (else notes also go to stderr). The coverage is read when saving;
  // outcomes replace `message`. Both outlive this object.
  SessionKeeper(std::string sessionPath, std::string autosavePath, bool canAsk, bool synchronous,
                const CoverageTracker& coverage, std::string& message);

  reading::ReadingSession& session() { return session_; }
  const reading::ReadingSession& session() const { return session_; }
  // A session file was read and waits for its scan (its view settings apply at once, the rest then).
  bool restorePending() const { return restorePending_; }
  const reading::ScanIdentity& identity() const { return identity_; }
  const std::string& sessionPath() const { return sessionPath_; }
  bool foreignPending() const { return !foreignReason_.empty(); }  // another scan's session, unanswered
  const std::string& fatalError() const { return fatalError_; }

  // A new scan is on screen. Restore: apply the session read now; Refused: headless, it is of another
  // scan (fatalError()), nothing of it applies and no autosave is opened; Ask: drawQuestions asks.
  enum class Opened { Nothing, Restore, Refused, Ask };
  Opened checkSession(const Volume& volume, const std::string& scanName, const std::string& seriesUid);
  // After checkSession (and the restore): the scan's autosave, offered when it holds other work.
  void openAutosave();

  // Every UI frame, after the session was filled with what is on screen: autosaves at once after a
  // change to the work (findings, bookmarks, the measurement), else every 2 s.
  void sync(double nowS);
  std::string flushAutosave();  // now; the error, "" when written or when there is no autosave
  bool autosaveOffered() const { return autosaveOffer_.has_value(); }
  // The offered autosave's work put into the session; returns the autosave (for its camera and coverage).
  std::optional<reading::ReadingSession> takeAutosaveOffer();
  void discardAutosave();
  const std::string& autosaveFile() const { return autosaveFile_; }

  // Writes the session file (or `path`); false with the reason in the message when it could not.
  bool save(const std::string& path = "", bool overwriteChanged = false);
  // <report base>-report.html and -report.json (reading::writeReportOfSession).
  void exportFindings(const reading::ReportScan& scan);
  std::string reportBase() const;  // the session path without its extension, or "corridor-reading"
  void addFindingShot(int findingId, std::string path) {
    findingShots_.emplace_back(findingId, std::move(path));
  }

  void requestClose(bool canAsk);  // see ReadingView::requestClose
  bool quitConfirmed() const { return quitConfirmed_; }
  bool quitAsked() const { return quitAsked_; }
  void closeQuitQuestion() { quitAsked_ = false; }

  // The open questions as ImGui windows centred in the window. What the reader chose that the caller
  // acts on: UseForeign (apply the session read, as Restore), NewReading (nothing of it applies),
  // RestoreAutosave (call takeAutosaveOffer).
  enum class Answer { None, UseForeign, NewReading, RestoreAutosave };
  Answer drawQuestions(int windowW, int windowH);

  void note(const std::string& line);  // to the message (and stderr when no one can answer)

 private:
  void requestAutosave(bool now);

  std::string sessionPath_, autosavePath_;
  bool canAsk_, synchronous_;
  const CoverageTracker& coverage_;
  std::string& message_;
  reading::ReadingSession session_;
  bool restorePending_ = false;
  reading::ReadingSession lastSaved_;
  std::optional<FileStamp> sessionStamp_;  // the session file as read (or "no file"): changed on disk?
  std::unique_ptr<reading::Autosaver> autosaver_;
  std::string autosaveFile_;
  std::string volumeName_;  // the scene's name of the scan
  std::string seriesUid_;   // and its DICOM series, if any
  reading::ScanIdentity identity_;
  double nowS_ = 0, lastAutosaveS_ = -1e9;
  reading::ReadingSession lastAutosaveRequest_;  // its findings, bookmarks, measurement
  std::optional<reading::ReadingSession> autosaveOffer_;
  std::string fatalError_;
  std::string foreignReason_;  // the session file is of another scan: asked before it is used
  bool askOverwrite_ = false;  // Save found the session file changed on disk
  bool quitAfterSave_ = false;
  bool saveFailedAtQuit_ = false, autosaveFailedAtQuit_ = false;
  bool quitAsked_ = false, quitConfirmed_ = false;
  char saveAsPath_[512] = {};
  std::vector<std::pair<int, std::string>> findingShots_;  // finding id -> screenshot written at marking
};

}  // namespace corridor::ui
