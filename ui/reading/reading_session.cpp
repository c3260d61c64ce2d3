#include "ui/reading/reading_session.h"

#include <algorithm>

namespace corridor::reading {
namespace {

constexpr Morphology kMorphologies[] = {Morphology::Unspecified, Morphology::Sessile,
                                        Morphology::Pedunculated, Morphology::Flat, Morphology::Mass};

bool isCategory(const std::string& text, char letter) {
  return text.size() == 2 && text[0] == letter && text[1] >= '0' && text[1] <= '4';
}

}  // namespace

const char* morphologyName(Morphology morphology) {
  switch (morphology) {
    case Morphology::Unspecified:
      return "unspecified";
    case Morphology::Sessile:
      return "sessile";
    case Morphology::Pedunculated:
      return "pedunculated";
    case Morphology::Flat:
      return "flat";
    case Morphology::Mass:
      return "mass";
  }
  return "unspecified";
}

std::optional<Morphology> morphologyFromName(const std::string& name) {
  for (Morphology m : kMorphologies)
    if (name == morphologyName(m)) return m;
  return std::nullopt;
}

bool isColonicCategory(const std::string& text) {
  return isCategory(text, 'C');
}
bool isExtracolonicCategory(const std::string& text) {
  return isCategory(text, 'E');
}

std::string suggestedCategory(const Finding& finding) {
  if (finding.morphology == Morphology::Mass) return "C4";
  const double size = finding.reportedSizeMm();
  if (size >= 10.0) return "C3";
  if (size >= 6.0) return "C2";
  if (size > 0.0) return "C1";
  return "";
}

std::string suggestedColonicCategory(const std::vector<Finding>& findings) {
  std::string worst = "C1";  // no polyp of 6 mm or more: a normal colon for C-RADS
  int intermediate = 0;      // polyps of 6-9 mm
  for (const Finding& f : findings) {
    const std::string own = isColonicCategory(f.cRads) ? f.cRads : suggestedCategory(f);
    if (own == "C2") ++intermediate;
    if (!own.empty()) worst = std::max(worst, own);
  }
  if (intermediate >= 3) worst = std::max(worst, std::string("C3"));
  return worst;
}

}  // namespace corridor::reading
