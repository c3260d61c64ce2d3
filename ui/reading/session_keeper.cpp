#include "ui/reading/session_keeper.h"

#include <imgui.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>

#include "ui/reading/findings_report.h"

namespace corridor::ui {
namespace {

void tooltip(const char* text) {
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", text);
}

}  // namespace

SessionKeeper::SessionKeeper(std::string sessionPath, std::string autosavePath, bool canAsk, bool synchronous,
                             const CoverageTracker& coverage, std::string& message)
    : sessionPath_(std::move(sessionPath)),
      autosavePath_(std::move(autosavePath)),
      canAsk_(canAsk),
      synchronous_(synchronous),
      coverage_(coverage),
      message_(message) {
  std::error_code ec;
  // symlink_status: a dangling link or a link loop is read (and refused by name), not taken for "new".
  const bool sessionExists =
      !sessionPath_.empty() &&
      std::filesystem::symlink_status(sessionPath_, ec).type() != std::filesystem::file_type::not_found;
  if (!sessionPath_.empty() && !sessionExists) sessionStamp_ = FileStamp{};  // "there was no file"
  if (sessionExists) {
    FileStamp stamp;
    reading::loadSession(sessionPath_, session_, &stamp);  // throws one line when refused
    sessionStamp_ = stamp;
    restorePending_ = true;  // the camera, panel and segment once the scan is on screen
  }
  lastSaved_ = session_;
  lastAutosaveRequest_ = session_;
}

void SessionKeeper::sync(double nowS) {
  nowS_ = nowS;
  // After every change to the work (findings, bookmarks, the measurement) at once, else every 2 s.
  const bool workChanged = session_.findings != lastAutosaveRequest_.findings ||
                           session_.bookmarks != lastAutosaveRequest_.bookmarks ||
                           session_.measurement != lastAutosaveRequest_.measurement;
  requestAutosave(workChanged);
}

std::optional<reading::ReadingSession> SessionKeeper::takeAutosaveOffer() {
  if (!autosaveOffer_) return std::nullopt;
  reading::ReadingSession saved = std::move(*autosaveOffer_);
  autosaveOffer_.reset();
  // The work comes back; the camera and the view with it, as a session file's would.
  session_.findings = saved.findings;
  session_.bookmarks = saved.bookmarks;
  session_.measurement = saved.measurement;
  session_.camera = saved.camera;
  return saved;
}

void SessionKeeper::requestAutosave(bool now) {
  // Not while an autosave of this scan is offered (it would be overwritten) or another scan's
  // session waits for its answer (its findings would be saved under this scan).
  if (!autosaver_ || autosaveOffer_ || !foreignReason_.empty()) return;
  if (!now && nowS_ - lastAutosaveS_ < 2.0) return;
  lastAutosaveS_ = nowS_;
  if (const reading::WallCoverage* c = coverage_.coverage()) session_.coverage = c->record();
  lastAutosaveRequest_ = session_;
  autosaver_->request(session_);
  if (synchronous_) autosaver_->flush();  // headless runs stay deterministic
  if (const std::string error = autosaver_->lastError(); !error.empty())
    message_ = "Autosave failed: " + error;
}

std::string SessionKeeper::flushAutosave() {
  if (!autosaver_ || !foreignReason_.empty()) return {};
  const bool work =
      !session_.findings.empty() || !session_.bookmarks.empty() || !session_.measurement.empty();
  if (autosaveOffer_) {
    if (!work) return {};  // nothing new: the offered autosave stays as it is
    // New work while the old autosave was never answered: the old one is kept beside it.
    const std::string kept = autosaveFile_ + ".previous";
    if (std::rename(autosaveFile_.c_str(), kept.c_str()) != 0)
      return autosaveFile_ + ": cannot keep the earlier autosave as " + kept + " (" + std::strerror(errno) +
             ")";
    note("the earlier autosave of this scan is kept as " + kept);
    autosaveOffer_.reset();
  }
  if (const reading::WallCoverage* c = coverage_.coverage()) session_.coverage = c->record();
  lastAutosaveRequest_ = session_;
  autosaver_->request(session_);
  return autosaver_->flush();
}

void SessionKeeper::note(const std::string& line) {
  message_ = line;
  if (!canAsk_) std::cerr << "corridor: note: " << line << "\n";
}

SessionKeeper::Opened SessionKeeper::checkSession(const Volume& volume, const std::string& scanName,
                                                  const std::string& seriesUid) {
  volumeName_ = scanName;
  seriesUid_ = seriesUid;
  identity_ = reading::scanIdentityOf(volume);
  if (!restorePending_) return Opened::Nothing;
  restorePending_ = false;
  std::string mismatch = reading::scanMismatch(session_.identity, identity_);
  if (mismatch.empty() && !session_.seriesUid.empty() && !seriesUid_.empty() &&
      session_.seriesUid != seriesUid_)
    mismatch = "recorded for DICOM series " + session_.seriesUid + ", this scan is series " + seriesUid_;
  if (!mismatch.empty() && !canAsk_) {
    fatalError_ = "session file '" + sessionPath_ + "': " + mismatch + "; not opened on this scan";
    session_ = reading::ReadingSession{};
    lastSaved_ = session_;
    return Opened::Refused;
  }
  if (!mismatch.empty()) {
    foreignReason_ = mismatch;  // asked in drawQuestions before anything of it is used
    return Opened::Ask;
  }
  return Opened::Restore;
}

void SessionKeeper::openAutosave() {
  autosaver_.reset();
  autosaveFile_.clear();
  autosaveOffer_.reset();
  if (autosavePath_.empty()) return;
  autosaveFile_ = autosavePath_.back() == '/'
                      ? autosavePath_ + reading::autosaveFileName(volumeName_, identity_)
                      : autosavePath_;
  autosaver_ = std::make_unique<reading::Autosaver>(autosaveFile_);
  std::error_code ec;
  if (!std::filesystem::exists(autosaveFile_, ec)) return;
  reading::ReadingSession saved;
  try {
    reading::loadSession(autosaveFile_, saved);
  } catch (const std::exception& e) {
    note(std::string(e.what()) + " (the autosave is left as it is)");
    autosaver_.reset();  // not overwritten: it may be a newer build's, or worth a look
    return;
  }
  const bool work = !saved.findings.empty() || !saved.bookmarks.empty();
  const bool sameScan = reading::scanMismatch(saved.identity, identity_).empty();
  if (!work || !sameScan || (saved.findings == session_.findings && saved.bookmarks == session_.bookmarks))
    return;
  autosaveOffer_ = std::move(saved);
  note("the autosave " + autosaveFile_ + " holds " + std::to_string(autosaveOffer_->findings.size()) +
       (autosaveOffer_->findings.size() == 1 ? " finding" : " findings") + " and " +
       std::to_string(autosaveOffer_->bookmarks.size()) +
       (autosaveOffer_->bookmarks.size() == 1 ? " bookmark" : " bookmarks") +
       " of this scan: Enter restores it");
}

void SessionKeeper::discardAutosave() {
  autosaveOffer_.reset();  // the next autosave replaces it
  message_ = "The autosave will be replaced by this reading";
}

void SessionKeeper::requestClose(bool canAsk) {
  const bool unsaved = session_.findings != lastSaved_.findings || session_.bookmarks != lastSaved_.bookmarks;
  if (!unsaved) {
    flushAutosave();
    quitConfirmed_ = true;
    return;
  }
  if (canAsk) {
    quitAsked_ = true;
    return;
  }
  // No one to answer: the work goes to the autosave before the viewer closes.
  if (const std::string error = flushAutosave(); !error.empty())
    std::cerr << "corridor: error: " << error << "\n";
  else if (autosaver_)
    note("unsaved findings and bookmarks are in the autosave " + autosaveFile_);
  else
    note("unsaved findings and bookmarks are not kept: there is no autosave (--autosave on keeps them)");
  quitConfirmed_ = true;
}

SessionKeeper::Answer SessionKeeper::drawQuestions(int windowW, int windowH) {
  Answer answer = Answer::None;
  auto centre = [&] {
    ImGui::SetNextWindowPos(ImVec2(float(windowW) * 0.5f, float(windowH) * 0.5f), ImGuiCond_Always,
                            ImVec2(0.5f, 0.5f));
  };
  constexpr ImGuiWindowFlags kFlags = ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoCollapse;
  if (!foreignReason_.empty()) {
    centre();
    ImGui::Begin("Session of another scan", nullptr, kFlags);
    ImGui::Text("%s", ("The session file " + sessionPath_ + " was").c_str());
    ImGui::Text("%s.", foreignReason_.c_str());
    if (ImGui::Button("Use it on this scan")) {
      foreignReason_.clear();
      session_.seriesUid.clear();
      answer = Answer::UseForeign;
    }
    tooltip("Show its findings and bookmarks on this scan (those outside it are dropped)");
    ImGui::SameLine();
    if (ImGui::Button("Start a new reading")) {
      foreignReason_.clear();
      session_ = reading::ReadingSession{};
      lastSaved_ = session_;
      answer = Answer::NewReading;
      sessionPath_.clear();  // Save must not overwrite the other scan's session
      sessionStamp_.reset();
      message_ = "New reading; Save writes corridor-reading.json";
    }
    tooltip("Leave the session file alone and read this scan from scratch");
    ImGui::End();
  } else if (autosaveOffer_) {
    centre();
    ImGui::Begin("Unsaved reading found", nullptr, kFlags);
    ImGui::Text("The autosave of this scan holds %zu findings and %zu bookmarks",
                autosaveOffer_->findings.size(), autosaveOffer_->bookmarks.size());
    ImGui::Text("that are not in the session opened.");
    if (ImGui::Button("Restore (Enter)")) answer = Answer::RestoreAutosave;
    tooltip("Bring them back into this reading");
    ImGui::SameLine();
    if (ImGui::Button("Discard")) discardAutosave();
    tooltip("Read on without them (the autosave is then replaced by this reading)");
    ImGui::End();
  }
  if (askOverwrite_) {
    centre();
    ImGui::Begin("Session changed on disk", nullptr, kFlags);
    ImGui::Text("%s changed on disk since it was opened.", sessionPath_.c_str());
    if (ImGui::Button("Overwrite it")) {
      askOverwrite_ = false;
      if (save("", true) && quitAfterSave_) quitConfirmed_ = true;
    }
    ImGui::SameLine();
    if (ImGui::Button("Cancel")) askOverwrite_ = quitAfterSave_ = false;
    ImGui::End();
  }
  if (!quitAsked_) return answer;
  centre();
  ImGui::Begin("Quit?", nullptr, kFlags);
  ImGui::Text("Findings or bookmarks are not saved to a session file.");
  if (ImGui::Button("Save and quit")) {
    quitAfterSave_ = true;
    saveFailedAtQuit_ = !save();
    if (!saveFailedAtQuit_ && !askOverwrite_) quitConfirmed_ = true;
  }
  tooltip("Write the session file with the findings and bookmarks, then close Corridor");
  ImGui::SameLine();
  if (ImGui::Button(autosaveFailedAtQuit_ ? "Quit and lose them" : "Quit")) {
    const std::string error = autosaveFailedAtQuit_ ? std::string() : flushAutosave();
    if (error.empty() && (autosaver_ || autosaveFailedAtQuit_)) {
      quitConfirmed_ = true;
    } else if (error.empty()) {
      autosaveFailedAtQuit_ = true;
      message_ = "There is no autosave: quitting now loses the findings";
    } else {
      autosaveFailedAtQuit_ = true;
      message_ = "The autosave could not be written: " + error;
    }
  }
  tooltip("Close Corridor without saving the session (the autosave keeps this reading)");
  ImGui::SameLine();
  if (ImGui::Button("Cancel (Esc)"))
    quitAsked_ = quitAfterSave_ = saveFailedAtQuit_ = autosaveFailedAtQuit_ = false;
  tooltip("Go back to the reading");
  if (saveFailedAtQuit_ || autosaveFailedAtQuit_) {
    ImGui::TextWrapped("%s", message_.c_str());
    ImGui::InputText("Save to", saveAsPath_, sizeof saveAsPath_);
    tooltip("Another file for the session, e.g. on a disk with room");
    if (ImGui::Button("Save there and quit") && saveAsPath_[0] && save(saveAsPath_)) {
      sessionPath_ = saveAsPath_;
      quitConfirmed_ = true;
    }
  }
  ImGui::End();
  return answer;
}

void SessionKeeper::exportFindings(const reading::ReportScan& scan) {
  const std::string html = reportBase() + "-report.html", json = reportBase() + "-report.json";
  try {
    const reading::FindingsReport report = reading::writeReportOfSession(session_, scan, html, json);
    message_ = "Wrote " + html + " and " + json + " (C-RADS " + report.colonic + ")";
  } catch (const std::exception& e) {
    message_ = std::string("Report not written: ") + e.what();
  }
}

std::string SessionKeeper::reportBase() const {
  return sessionPath_.empty() ? std::string("corridor-reading")
                              : std::filesystem::path(sessionPath_).replace_extension().string();
}

bool SessionKeeper::save(const std::string& to, bool overwriteChanged) {
  const std::string own = sessionPath_.empty() ? std::string("corridor-reading.json") : sessionPath_;
  const std::string path = to.empty() ? own : to;
  if (const reading::WallCoverage* c = coverage_.coverage()) session_.coverage = c->record();
  session_.identity = identity_;
  // Edits made on disk since the file was read are not overwritten without asking.
  const std::optional<FileStamp> expected =
      path == sessionPath_ && !overwriteChanged ? sessionStamp_ : std::nullopt;
  try {
    const FileStamp written = reading::saveSession(path, session_, expected);
    if (path == sessionPath_) sessionStamp_ = written;
    lastSaved_ = session_;
    message_ = "Saved " + path;
    return true;
  } catch (const ChangedOnDiskError& e) {
    askOverwrite_ = true;
    message_ = e.what();
  } catch (const std::exception& e) {
    message_ = std::string("Not saved: ") + e.what();
  }
  return false;
}

}  // namespace corridor::ui
