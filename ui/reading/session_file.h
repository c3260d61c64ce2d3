#pragma once
// Reading sessions as JSON files (nlohmann-json): a versioned format, written atomically (a
// temporary file renamed over the old one) and refused whole when not understood.
//
// Format (version 2): {"format": "corridor-reading-session", "version": 2, "scan": {"path", "series_uid"},
// "camera": CAMERA, "findings": [{"id", "position_mm": [x,y,z], "voxel": [i,j,k], "size_mm", "note",
// "camera"}], "bookmarks": [{"name", "camera"}], "coverage": {"cell_dims": [i,j,k], "seen_runs":
// [[first, count], ...]}, "transfer_function": {"name", "file", "shift_hu", "points": [[hu, opacity, r, g,
// b]]}, "view": {"render_mode", "shading", "render_scale", "window_width", "window_level", "window_preset",
// "show_slices", "show_coverage_tint", "show_panel", "autopilot_speed_mm_s"}, "segment": null | {"voxel":
// [i,j,k]}}; version 1 lacks transfer_function.file, view.show_panel, view.autopilot_speed_mm_s and
// segment (read as their defaults); CAMERA = {"position", "forward", "up": [x,y,z] world mm,
// "projection": "perspective" | "parallel", "fov_deg", "view_width_mm"}.
#include <string>

#include "ui/reading/reading_session.h"

namespace corridor::reading {

std::string sessionToJson(const ReadingSession& session);
// Throws std::runtime_error with a one-line reason: malformed or truncated JSON, another format or
// version, a missing or mistyped field, a non-finite number.
ReadingSession sessionFromJson(const std::string& text);

// Writes path + ".tmp" and renames it over `path`, so a crash leaves the old file or the new one.
// Throws std::runtime_error "session file 'PATH': ..." when it cannot write.
void saveSession(const std::string& path, const ReadingSession& session);
// Replaces `into` with the session in `path` only when the whole file is understood; otherwise
// throws std::runtime_error "session file 'PATH': <reason>" (one line) and `into` is unchanged.
void loadSession(const std::string& path, ReadingSession& into);

// Where autosaves go: "corridor-reading.autosave.json" in the current working directory.
std::string defaultAutosavePath();

// Saves after every change: save() writes only when the session differs from the last one written.
class Autosaver {
 public:
  explicit Autosaver(std::string path = defaultAutosavePath()) : path_(std::move(path)) {}
  const std::string& path() const { return path_; }
  // Returns true when it wrote the file. Throws as saveSession does.
  bool save(const ReadingSession& session);

 private:
  std::string path_;
  ReadingSession last_;
  bool written_ = false;
};

}  // namespace corridor::reading
