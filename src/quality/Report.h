// eikomesh — the HTML quality report a user can look at (issue #6).
// SPDX-License-Identifier: AGPL-3.0-or-later
#pragma once

#include "mesh/HybridMesh.h"

#include <string>
#include <utility>
#include <vector>

namespace eiko {

struct ReportInput {
    std::string title;
    const HybridMesh* mesh = nullptr;
    std::vector<double> nes, aspectRatio, volume;            // per cell (aspect ratio 0 for non-prisms)
    std::vector<std::pair<std::string, double>> timings;      // stage -> seconds
    std::vector<std::pair<std::string, std::string>> summary; // free key/value rows (coverage, counts, ...)
    std::string tablesText;                                    // the paper's Tables 1-4 as text
    Vec3 cutPoint = Vec3::Zero(), cutNormal = Vec3::UnitZ();
    bool hasCut = false;
};

/// The NES quality classes of Wang & Murgie 2006, Table 4: Excellent [0, .25), Good [.25, .5),
/// Fair [.5, .75), Poor [.75, .9), Bad [.9, 1]. Returns the class index 0..4 of a value.
int nesClass(double nes);
/// Class names in nesClass order.
const std::vector<std::string>& nesClassNames();

/// Self-contained HTML (inline SVG): NES histogram with the classes Excellent/Good/Fair/Poor/Bad, aspect-ratio
/// histogram (10 bins), per-layer prism volume table, summary, timings, and the mesh cut. Atomic write.
/// The document is well-formed XML (XHTML syntax), so it parses with any XML parser.
/// Throws InputError when a per-cell vector is non-empty but does not match mesh->numCells().
void writeReport(const std::string& path, const ReportInput& input);

/// The same document as a string (what writeReport writes).
std::string reportHtml(const ReportInput& input);

} // namespace eiko
