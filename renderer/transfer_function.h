#pragma once
// Piecewise-linear transfer function HU -> (opacity, RGB), and the per-frame lookup table the
// ray casters read.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace corridor {

struct ControlPoint {
  double hu = 0;
  double opacity = 0;          // per millimetre of ray (see TransferLut), in [0, 1]
  double r = 0, g = 0, b = 0;  // [0, 1]
  bool operator==(const ControlPoint&) const = default;
};

// Control points sorted by HU; below the first and above the last the end values hold.
class TransferFunction {
 public:
  TransferFunction() = default;
  explicit TransferFunction(std::vector<ControlPoint> points);  // throws std::invalid_argument

  // Text format: one control point per line, "HU opacity r g b"; '#' starts a comment.
  // Throws std::runtime_error naming the line on malformed input.
  static TransferFunction parse(const std::string& text);
  static TransferFunction load(const std::string& path);
  std::string serialize() const;

  // Colonoscopy preset: air clear, mucosa opaque and pink from about -600 HU up.
  static TransferFunction colonoscopyPreset();
  // Same shape for bronchoscopy: airway wall from about -700 HU.
  static TransferFunction bronchoscopyPreset();
  // "bronchus" -> bronchoscopyPreset(), anything else (the command line checks names) -> colonoscopy.
  static TransferFunction presetNamed(const std::string& name);

  // Returns a copy whose opacity ramp is moved by shiftHu (window/level-style adjustment).
  TransferFunction shifted(double shiftHu) const;

  const std::vector<ControlPoint>& points() const { return points_; }
  bool operator==(const TransferFunction& other) const { return points_ == other.points_; }
  double opacityAt(double hu) const;
  std::array<double, 3> colourAt(double hu) const;
  // Hash of the opacity part only: classification must be rebuilt exactly when this changes.
  uint64_t opacityHash() const;

 private:
  std::vector<ControlPoint> points_;
};

// One entry per int16 HU value, with opacity already corrected for the ray step so that a
// sample's alpha is 1 - (1 - opacity)^(step / 1 mm). Ray casters interpolate between entries.
struct TransferLut {
  static constexpr int kOffset = 32768;
  static constexpr int kSize = 65536 + 1;  // one extra so interpolation at 32767 reads in range
  // One 16-byte entry per value so a sample's opacity and colour come from one cache line.
  struct alignas(16) Entry {
    float alpha, red, green, blue;  // alpha step-corrected
  };
  std::vector<Entry> entries;
  std::vector<uint32_t> nonZeroPrefix;  // nonZeroPrefix[i] = count of entries[j].alpha > 0 for j < i
  uint64_t transparentSetHash = 0;      // of which entries have zero alpha: classification's input

  void build(const TransferFunction& tf, double stepMm);
  // True when every entry in [lo, hi] HU has zero alpha.
  bool transparentOver(int lo, int hi) const;
};

}  // namespace corridor
