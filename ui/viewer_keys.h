#pragma once
// The viewer's keys and mouse actions, one row each: what to press, then what it does. The help window
// (F1 or ?) shows these rows and `corridor view --help` prints them, and the man page is made from that
// help text, so the three stay in step.

namespace corridor::ui {

inline constexpr const char* kViewerKeys[][2] = {
    {"Left-drag in 3-D", "look around"},
    {"Click in 3-D", "pick the wall point (shown on the slices)"},
    {"M, then two clicks", "measure a distance in mm"},
    {"W/S A/D R/F, arrows", "fly forward/back, sideways, up/down"},
    {"Q/E", "roll (Shift: faster)"},
    {"Space / B / Home", "autopilot play-pause / reverse / back to the start"},
    {"Click a slice", "as chosen in the panel: move the camera, pick, caliper or HU region"},
    {"Click in 3-D or pick on a slice", "every slice re-centres on the point (Follow camera: back)"},
    {"Wheel on a slice", "next or previous slice"},
    {"Right-drag on a slice", "window width (sideways) and level (up-down)"},
    {"Shift+click gas on a slice", "fly that gas region as a segment, with its own centerline"},
    {"V", "show or hide the slices (full-window 3-D view)"},
    {"T", "translucency: colour the wall round the pick by what is behind"},
    {"N / O / C", "mark a finding / its morphology / the C-RADS category"},
    {"Ctrl+S / Ctrl+E", "save the session / export the findings report"},
    {"U", "tagged scans: the cleansed or the unsubtracted rendering"},
    {"Tab", "show or hide the panel"},
    {"F1 or ?", "this help"},
    {"Esc", "close the help or quit question, leave a mode, clear the pick"},
    {"Ctrl+Q", "quit (asks first when findings are not saved)"},
};

}  // namespace corridor::ui
