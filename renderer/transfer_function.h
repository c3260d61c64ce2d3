#pragma once
// Piecewise-linear transfer function HU -> (opacity, RGB), and the per-frame lookup table the
// ray casters read. Its file format is read and written by io/transfer_function_file.h.
#include <array>
#include <cstdint>
#include <string>
#include <utility>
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
// sample's alpha is 1 - (1 - opacity)^(step / 1 mm); it defines the transparent set classification
// uses. The ray casters composite segments from `segments`.
//
// `segments` is the pre-integrated table (Engel, Kraus and Ertl 2001): for one ray step whose value
// runs linearly from a front value to a back value (HU), the segment's opacity and opacity-weighted
// colour, integrated front to back through the transfer function: opacity per mm read as extinction
// -ln(1 - opacity) per mm (opacity capped at 1 - 1e-6), extinction and colour sampled at whole HU and
// linear in between. Nodes are spaced evenly over [segmentLoHu, segmentHiHu], the span outside which
// the function is constant; values outside are clamped to it. Casters interpolate bilinearly between
// the four nodes around (front, back).
struct TransferLut {
  static constexpr int kOffset = 32768;
  static constexpr int kSize = 65536 + 1;    // one extra so interpolation at 32767 reads in range
  static constexpr int kSegmentNodes = 256;  // per axis of `segments`
  // One 16-byte entry per value so a sample's opacity and colour come from one cache line.
  struct alignas(16) Entry {
    float alpha, red, green, blue;  // alpha step-corrected
  };
  std::vector<Entry> entries;
  std::vector<uint32_t> nonZeroPrefix;  // nonZeroPrefix[i] = count of entries[j].alpha > 0 for j < i
  uint64_t transparentSetHash = 0;      // of the zero-alpha entries and the margin: classification's input

  // Segment table, kSegmentNodes^2 entries, front-major: segments[front * kSegmentNodes + back] holds
  // the segment's opacity and its opacity-weighted red, green, blue (each at most the opacity).
  std::vector<Entry> segments;
  // Per node pair, where along the segment (0 front .. 1 back) its colour comes from: the centroid of
  // its contribution, 0.5 where it is transparent. Shading is evaluated there.
  std::vector<float> segmentCentres;
  float segmentLoHu = 0, segmentHiHu = 1;  // HU of node 0 and of the last node
  float segmentNodesPerHu = 1;             // (kSegmentNodes - 1) / span, rounded so the last node is reached
  // A bilinear lookup reads nodes up to one node spacing from its values: a margin of one spacing + 1 HU
  // (HU) inside a transparent run always suffices. The space ranges below are never narrower than the
  // runs shrunk by it, and usually wider: they are placed at the table's actual zero nodes.
  int classifyMarginHu = 1;
  // Voxel HU ranges [first, second], sorted and disjoint, within which every value has zero per-value
  // alpha and every pair of values (front, back) reads only all-zero nodes of `segments` (as the
  // kernels' segmentNode locates them): a cell whose voxels all lie in one range is space.
  std::vector<std::pair<int, int>> spaceRanges;
  // Segments whose values both lie below this (HU) read only zero nodes: transparent without a lookup
  // (the values up to the first space range's end when it starts at the table's first node);
  // -infinity when there is no such range.
  float segmentClearBelowHu = 0;
  int transparentRuns = 0;  // maximal runs of zero-alpha entries
  double builtStepMm = 0;   // the step the tables were built for

  // Builds both tables; the segment table on `threads` threads (0: all).
  void build(const TransferFunction& tf, double stepMm, int threads = 0);
  // True when every entry in [lo, hi] HU has zero alpha.
  bool transparentOver(int lo, int hi) const;
  // True when one space range holds [lo, hi] HU: classification's definition of a space cell.
  bool spaceOver(int lo, int hi) const;
  // The segment integral for values front -> back over stepMm, composited from `substeps` equal pieces
  // at their midpoints' extinction and colour: the reference tests compare the table against.
  static Entry integrateSegment(const TransferFunction& tf, double front, double back, double stepMm,
                                int substeps);
};

}  // namespace corridor
