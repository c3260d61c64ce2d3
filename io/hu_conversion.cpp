#include "io/hu_conversion.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include "io/volume_io.h"

namespace corridor {
namespace {

// Samples per parallel task: large enough that task overhead is negligible next to the work.
constexpr size_t kGrainSamples = size_t(1) << 18;

template <typename T>
HuConversionCounts convertRange(const unsigned char* stored, size_t begin, size_t end, double slope,
                                double intercept, int16_t* out) {
  HuConversionCounts counts;
  for (size_t i = begin; i < end; ++i) {
    T sample;
    std::memcpy(&sample, stored + i * sizeof(T), sizeof(T));
    double v = double(sample) * slope + intercept;
    if (!std::isfinite(v)) {
      ++counts.nonFinite;
      v = -1024;
    } else if (v < -32768) {
      ++counts.clippedLow;
      v = -32768;
    } else if (v > 32767) {
      ++counts.clippedHigh;
      v = 32767;
    }
    out[i] = int16_t(std::lround(v));
  }
  return counts;
}

template <typename T>
HuConversionCounts convertTyped(const void* stored, size_t count, double slope, double intercept,
                                int16_t* out) {
  const auto* bytes = static_cast<const unsigned char*>(stored);
  std::atomic<size_t> low{0}, high{0}, nonFinite{0};
  tbb::parallel_for(
      tbb::blocked_range<size_t>(0, count, kGrainSamples), [&](const tbb::blocked_range<size_t>& r) {
        const HuConversionCounts c = convertRange<T>(bytes, r.begin(), r.end(), slope, intercept, out);
        low += c.clippedLow;
        high += c.clippedHigh;
        nonFinite += c.nonFinite;
      });
  return {low.load(), high.load(), nonFinite.load()};
}

}  // namespace

SampleType sampleTypeNamed(const std::string& name) {
  static const std::pair<const char*, SampleType> kNames[] = {
      {"int8", SampleType::Int8},      {"uint8", SampleType::UInt8},   {"int16", SampleType::Int16},
      {"uint16", SampleType::UInt16},  {"int32", SampleType::Int32},   {"uint32", SampleType::UInt32},
      {"int64", SampleType::Int64},    {"uint64", SampleType::UInt64}, {"float32", SampleType::Float32},
      {"float64", SampleType::Float64}};
  for (const auto& [text, type] : kNames)
    if (name == text) return type;
  throw std::runtime_error("unsupported scalar type " + name);
}

size_t bytesPerSample(SampleType type) {
  switch (type) {
    case SampleType::Int8:
    case SampleType::UInt8:
      return 1;
    case SampleType::Int16:
    case SampleType::UInt16:
      return 2;
    case SampleType::Int32:
    case SampleType::UInt32:
    case SampleType::Float32:
      return 4;
    case SampleType::Int64:
    case SampleType::UInt64:
    case SampleType::Float64:
      return 8;
  }
  return 0;
}

HuConversionCounts convertToHu(const void* stored, SampleType type, size_t count, double slope,
                               double intercept, int16_t* out) {
  if (type == SampleType::Int16 && slope == 1.0 && intercept == 0.0) {
    if (stored != out) std::memcpy(out, stored, count * sizeof(int16_t));
    return {};
  }
  switch (type) {
    case SampleType::Int8:
      return convertTyped<int8_t>(stored, count, slope, intercept, out);
    case SampleType::UInt8:
      return convertTyped<uint8_t>(stored, count, slope, intercept, out);
    case SampleType::Int16:
      return convertTyped<int16_t>(stored, count, slope, intercept, out);
    case SampleType::UInt16:
      return convertTyped<uint16_t>(stored, count, slope, intercept, out);
    case SampleType::Int32:
      return convertTyped<int32_t>(stored, count, slope, intercept, out);
    case SampleType::UInt32:
      return convertTyped<uint32_t>(stored, count, slope, intercept, out);
    case SampleType::Int64:
      return convertTyped<int64_t>(stored, count, slope, intercept, out);
    case SampleType::UInt64:
      return convertTyped<uint64_t>(stored, count, slope, intercept, out);
    case SampleType::Float32:
      return convertTyped<float>(stored, count, slope, intercept, out);
    case SampleType::Float64:
      return convertTyped<double>(stored, count, slope, intercept, out);
  }
  throw std::logic_error("convertToHu: unknown sample type");
}

void swapSampleBytes(void* samples, size_t size, size_t count) {
  if (size < 2) return;
  auto* bytes = static_cast<unsigned char*>(samples);
  tbb::parallel_for(tbb::blocked_range<size_t>(0, count, kGrainSamples),
                    [&](const tbb::blocked_range<size_t>& r) {
                      for (size_t i = r.begin(); i < r.end(); ++i)
                        std::reverse(bytes + i * size, bytes + (i + 1) * size);
                    });
}

void addHuConversionNotes(LoadReport* report, const HuConversionCounts& counts) {
  if (!report) return;
  if (counts.clippedLow)
    report->notes.push_back(std::to_string(counts.clippedLow) + " voxels below -32768 HU clipped to -32768");
  if (counts.clippedHigh)
    report->notes.push_back(std::to_string(counts.clippedHigh) + " voxels above 32767 HU clipped to 32767");
  if (counts.nonFinite)
    report->notes.push_back(std::to_string(counts.nonFinite) + " NaN/infinite voxels set to -1024 HU (air)");
}

}  // namespace corridor
