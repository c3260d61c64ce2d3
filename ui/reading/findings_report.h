#pragma once
// The findings list as a short report for the referring clinician or a script: Markdown (a table
// and one section per finding with its screenshot) or CSV (one row per finding).
#include <functional>
#include <string>

#include "ui/reading/reading_session.h"

namespace corridor::reading {

// Called once per finding; writes a screenshot of finding.camera if it wants to and returns the
// image's path as the report should link it (empty: no screenshot).
using FindingScreenshot = std::function<std::string(const Finding& finding)>;

std::string findingsMarkdown(const ReadingSession& session, const FindingScreenshot& screenshot = {});
// Header: id,x_mm,y_mm,z_mm,voxel_i,voxel_j,voxel_k,size_mm,note,screenshot; notes quoted as CSV needs.
std::string findingsCsv(const ReadingSession& session, const FindingScreenshot& screenshot = {});
// By extension: .md or .csv. Throws std::runtime_error "report 'PATH': ..." for another extension or
// a write failure.
void exportFindingsReport(const std::string& path, const ReadingSession& session,
                          const FindingScreenshot& screenshot = {});

}  // namespace corridor::reading
