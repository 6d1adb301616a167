// eikomesh — cell quality: normalised equiangular skewness, the prism aspect ratio of Wang & Murgie
// (IMR 2006) §4 eq. (4), volumes and corner Jacobians, summarised in the layout of their Tables 1–4.
// SPDX-License-Identifier: AGPL-3.0-or-later
#pragma once

#include "mesh/HybridMesh.h"

#include <nlohmann/json.hpp>

#include <array>
#include <cstddef>
#include <string>
#include <vector>

namespace eiko {

/// Quality of one cell.
///  nes         normalised equiangular skewness: max over the cell's faces of
///              max((θmax−θe)/(180−θe), (θe−θmin)/θe), θe = 60° (triangles), 90° (quads); 0 ideal, 1 worst
///  aspectRatio prisms (wedges) only, else 0: mean lateral edge length / mean circumradius of the two
///              triangles (paper eq. 4; ≪ 1 for thin boundary-layer prisms)
///  volume      signed volume (positive for a valid, correctly oriented cell)
///  minJacobian the smallest corner Jacobian scaled by its three edge lengths (1 = right-angled corner,
///              ≤ 0 = inverted or degenerate corner)
struct CellQuality {
    double nes;
    double aspectRatio;
    double volume;
    double minJacobian;
    double foamAspect; ///< OpenFOAM checkMesh's cell aspect ratio (it fails a mesh with one past 1000)
};

/// Normalised equiangular skewness of one planar polygon given by its corner angles in degrees.
double faceSkewness(const double* anglesDeg, int n);

/// Quality of every cell of the mesh (TBB parallel over cells).
std::vector<CellQuality> cellQuality(const HybridMesh& mesh);

/// NES classes of the paper's Table 4: Excellent < 0.25 ≤ Good < 0.5 ≤ Fair < 0.75 ≤ Poor < 0.9 ≤ Bad.
constexpr std::array<double, 4> kNesClassBounds{0.25, 0.5, 0.75, 0.9};
const char* nesClassLabel(int c); ///< 0..4 -> "Excellent" .. "Bad"
int nesClassOf(double nes);

/// Mesh-level summary in the layout of the paper's Tables 1–4.
struct QualityReport {
    struct Range {
        std::size_t count = 0;
        double min = 0, max = 0;
    };
    std::size_t cells = 0, points = 0;
    std::vector<Range> layerVolume;          ///< Table 1: [k-1] = prisms/hexes of layer k (region k)
    std::vector<std::pair<CellType, Range>> typeVolume; ///< Table 2: per cell type present
    // Table 3: aspect ratio of prisms, 10 equal bins between min and max.
    std::size_t prisms = 0;
    double aspectMin = 0, aspectMax = 0, aspectMean = 0;
    std::array<std::size_t, 10> aspectHistogram{};
    // Table 4: NES classes over all cells, and over prisms (wedges) alone as the paper does.
    std::array<std::size_t, 5> nesClasses{};
    std::array<std::size_t, 5> nesClassesPrisms{};
    double nesMean = 0, nesMax = 0, nesMeanPrisms = 0;
    std::size_t badCells = 0;     ///< NES ≥ 0.9
    std::size_t invalidCells = 0; ///< min corner Jacobian ≤ 0 or volume ≤ 0
    double minJacobian = 0;       ///< worst scaled corner Jacobian

    /// The paper's Tables 1–4 as plain text.
    std::string tables() const;
    nlohmann::json toJson() const;
};

/// Summarises per-cell qualities `q` (from cellQuality(mesh)) of `mesh`.
QualityReport summarizeQuality(const HybridMesh& mesh, const std::vector<CellQuality>& q);

} // namespace eiko
