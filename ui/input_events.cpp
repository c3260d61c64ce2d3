#include "ui/input_events.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <map>
#include <sstream>
#include <stdexcept>

#include "io/text_file.h"

namespace corridor::ui {

int keyFromName(const std::string& name) {
  std::string n = name;
  std::transform(n.begin(), n.end(), n.begin(), [](unsigned char c) { return char(std::toupper(c)); });
  if (n.size() == 1 && ((n[0] >= 'A' && n[0] <= 'Z') || (n[0] >= '0' && n[0] <= '9'))) return n[0];
  static const std::map<std::string, int> named = {
      {"SPACE", keys::Space},         {"ESCAPE", keys::Escape},
      {"ENTER", keys::Enter},         {"TAB", keys::Tab},
      {"BACKSPACE", keys::Backspace}, {"DELETE", keys::Delete},
      {"RIGHT", keys::Right},         {"LEFT", keys::Left},
      {"DOWN", keys::Down},           {"UP", keys::Up},
      {"PAGEUP", keys::PageUp},       {"PAGEDOWN", keys::PageDown},
      {"HOME", keys::Home},           {"END", keys::End},
      {"SHIFT", keys::LeftShift},     {"CTRL", keys::LeftControl},
      {"ALT", keys::LeftAlt},         {"F1", keys::F1}};
  auto it = named.find(n);
  return it == named.end() ? -1 : it->second;
}

namespace {

int buttonFromName(const std::string& name) {
  if (name == "left") return 0;
  if (name == "right") return 1;
  if (name == "middle") return 2;
  return -1;
}

}  // namespace

std::vector<ScriptedEvent> parseEventScript(const std::string& text) {
  std::vector<ScriptedEvent> events;
  double lastTime = 0;
  forEachContentLine(text, [&events, &lastTime](std::istringstream& fields, int lineNo) {
    std::string first;
    fields >> first;
    auto fail = [&](const std::string& why) {
      throw std::runtime_error("event script line " + std::to_string(lineNo) + ": " + why);
    };
    double t = 0;
    try {
      size_t used = 0;
      t = std::stod(first, &used);
      if (used != first.size()) fail("time '" + first + "' is not a number");
    } catch (const std::logic_error&) {
      fail("time '" + first + "' is not a number");
    }
    // NaN would pass the ordering check and inf or 1e9 would run (and grow) for ever: bounded here.
    if (!(std::isfinite(t) && t >= 0 && t <= 3600))
      fail("time '" + first + "' is not a finite number of seconds in 0..3600");
    if (t < lastTime) fail("times must not decrease");
    lastTime = t;
    std::string verb;
    if (!(fields >> verb)) fail("missing event name");
    InputEvent e;
    if (verb == "key_down" || verb == "key_up" || verb == "key_press") {
      std::string keyName;
      if (!(fields >> keyName)) fail("missing key");
      e.key = keyFromName(keyName);
      if (e.key < 0) fail("unknown key '" + keyName + "'");
      e.type = verb == "key_up" ? EventType::KeyUp : EventType::KeyDown;
      events.push_back({t, e});
      if (verb == "key_press") {
        e.type = EventType::KeyUp;
        events.push_back({t, e});
      }
    } else if (verb == "mouse_move") {
      e.type = EventType::MouseMove;
      if (!(fields >> e.x >> e.y)) fail("mouse_move needs x y");
      events.push_back({t, e});
    } else if (verb == "mouse_down" || verb == "mouse_up" || verb == "click") {
      std::string b = "left";
      fields >> b;
      e.button = buttonFromName(b);
      if (e.button < 0) fail("unknown mouse button '" + b + "'");
      e.type = verb == "mouse_up" ? EventType::MouseUp : EventType::MouseDown;
      events.push_back({t, e});
      if (verb == "click") {
        e.type = EventType::MouseUp;
        events.push_back({t, e});
      }
    } else if (verb == "close") {
      e.type = EventType::Close;
      events.push_back({t, e});
    } else if (verb == "scroll") {
      e.type = EventType::Scroll;
      if (!(fields >> e.scroll)) fail("scroll needs a number of notches");
      // A wheel gives a few notches an event; 1e308 would fly the camera out of any volume unnoticed.
      if (!(std::isfinite(e.scroll) && std::abs(e.scroll) <= kMaxScrollNotches))
        fail("scroll of " + std::to_string(e.scroll) + " notches is outside -" +
             std::to_string(int(kMaxScrollNotches)) + ".." + std::to_string(int(kMaxScrollNotches)));
      events.push_back({t, e});
    } else {
      fail("unknown event '" + verb + "'");
    }
    std::string extra;
    if (fields >> extra) fail("unexpected '" + extra + "'");
  });
  return events;
}

std::vector<ScriptedEvent> loadEventScript(const std::string& path) {
  return parseTextFile(path, "event script", [](const std::string& text) { return parseEventScript(text); });
}

}  // namespace corridor::ui
