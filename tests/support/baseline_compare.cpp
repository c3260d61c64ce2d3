#include "baseline_compare.h"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <sstream>
#include <vector>

#include "io/png_image.h"

namespace corridor::test {

namespace {

std::string failureDirectory(const std::string& requested) {
  if (!requested.empty()) return requested;
  if (const char* env = std::getenv("CORRIDOR_BASELINE_FAILURE_DIR"); env && *env) return env;
  return "baseline-failures";
}

bool updating() {
  const char* env = std::getenv("CORRIDOR_UPDATE_BASELINES");
  return env && std::string(env) == "1";
}

}  // namespace

BaselineResult compareWithBaseline(const uint8_t* rgba, int width, int height,
                                   const std::string& baselinePath, const BaselineTolerance& tolerance,
                                   const std::string& failureDir) {
  namespace fs = std::filesystem;
  BaselineResult r;
  std::vector<uint8_t> opaque(rgba, rgba + size_t(width) * size_t(height) * 4);
  for (size_t i = 3; i < opaque.size(); i += 4) opaque[i] = 255;
  if (updating()) {
    fs::create_directories(fs::path(baselinePath).parent_path());
    writePng(baselinePath, width, height, opaque.data());
    r.passed = r.baselineWritten = true;
    r.psnrDb = std::numeric_limits<double>::infinity();
    r.message = "baseline written: " + baselinePath;
    return r;
  }

  std::string name = fs::path(baselinePath).stem().string();
  fs::path dir = failureDirectory(failureDir);
  auto writeFailure = [&](const std::vector<uint8_t>* diff) {
    fs::create_directories(dir);
    r.actualPath = (dir / (name + ".actual.png")).string();
    writePng(r.actualPath, width, height, opaque.data());
    if (diff) {
      r.diffPath = (dir / (name + ".diff.png")).string();
      writePng(r.diffPath, width, height, diff->data());
    }
  };

  Rgba8Image baseline;
  if (!fs::exists(baselinePath)) {
    writeFailure(nullptr);
    r.message = "no baseline " + baselinePath + " (actual image: " + r.actualPath +
                "; run with CORRIDOR_UPDATE_BASELINES=1 to create it)";
    return r;
  }
  baseline = readPng(baselinePath);
  if (baseline.width != width || baseline.height != height) {
    writeFailure(nullptr);
    std::ostringstream m;
    m << "size " << width << "x" << height << " differs from baseline " << baselinePath << " ("
      << baseline.width << "x" << baseline.height << "); actual image: " << r.actualPath;
    r.message = m.str();
    return r;
  }

  size_t pixels = size_t(width) * size_t(height), differing = 0;
  double squaredError = 0;
  std::vector<uint8_t> diff(pixels * 4);
  for (size_t p = 0; p < pixels; ++p) {
    int worst = 0;
    for (int c = 0; c < 3; ++c) {
      int d = int(opaque[p * 4 + size_t(c)]) - int(baseline.rgba[p * 4 + size_t(c)]);
      squaredError += double(d) * d;
      worst = std::max(worst, std::abs(d));
    }
    bool differs = worst > tolerance.channelTolerance;
    differing += differs;
    uint8_t grey = uint8_t((baseline.rgba[p * 4] + baseline.rgba[p * 4 + 1] + baseline.rgba[p * 4 + 2]) / 12);
    diff[p * 4 + 0] = differs ? 255 : grey;
    diff[p * 4 + 1] = differs ? 0 : grey;
    diff[p * 4 + 2] = differs ? 0 : grey;
    diff[p * 4 + 3] = 255;
  }
  double mse = squaredError / double(pixels * 3);
  r.psnrDb = mse > 0 ? 10.0 * std::log10(255.0 * 255.0 / mse) : std::numeric_limits<double>::infinity();
  r.differingShare = double(differing) / double(pixels);
  r.passed = r.differingShare <= tolerance.maxDifferingShare && r.psnrDb >= tolerance.minPsnrDb;
  std::ostringstream m;
  m << fs::path(baselinePath).filename().string() << ": " << 100.0 * r.differingShare
    << "% pixels differ by more than " << tolerance.channelTolerance << " (allowed "
    << 100.0 * tolerance.maxDifferingShare << "%), PSNR " << r.psnrDb << " dB (need " << tolerance.minPsnrDb
    << ")";
  if (!r.passed) {
    writeFailure(&diff);
    m << "; actual: " << r.actualPath << ", diff: " << r.diffPath;
  }
  r.message = m.str();
  return r;
}

}  // namespace corridor::test
