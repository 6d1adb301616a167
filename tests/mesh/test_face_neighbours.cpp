// faceNeighbours: against a map of all cell faces by their sorted nodes — every face of a conforming
// mesh found on exactly the cell that shares it (symmetrically), boundary faces on none, a face on three
// cells reported, a triangle whose nodes lie on a quad face not taken for that face.
// SPDX-License-Identifier: AGPL-3.0-or-later
#include "common/Keys.h"
#include "core/Core.h"
#include "mesh/FaceNeighbours.h"
#include "mesh/MeshCheck.h"
#include "mesh/MeshFixtures.h"

#include <gtest/gtest.h>

#include <map>

using namespace eiko;

namespace {

/// (sorted face nodes) -> the cells that have the face.
std::map<FaceKey, std::vector<std::int32_t>> facesByKey(const HybridMesh& m)
{
    std::map<FaceKey, std::vector<std::int32_t>> byKey;
    for (std::size_t c = 0; c < m.numCells(); ++c) {
        const CellFaceTable& T = cellFaces(m.cellType[c]);
        for (int f = 0; f < T.numFaces; ++f) {
            std::int32_t v[4];
            for (int k = 0; k < T.faceSize[f]; ++k) v[k] = m.cell(c)[T.node[f][k]];
            byKey[faceKey(v, T.faceSize[f])].push_back(static_cast<std::int32_t>(c));
        }
    }
    return byKey;
}

void expectMatchesTheMap(const HybridMesh& m)
{
    std::int64_t shared3 = 7;
    const std::vector<std::int32_t> nb = faceNeighbours(m, &shared3);
    EXPECT_EQ(shared3, -1);
    const auto byKey = facesByKey(m);
    std::size_t boundary = 0, internal = 0;
    for (std::size_t c = 0; c < m.numCells(); ++c) {
        const CellFaceTable& T = cellFaces(m.cellType[c]);
        for (int f = 0; f < T.numFaces; ++f) {
            std::int32_t v[4];
            for (int k = 0; k < T.faceSize[f]; ++k) v[k] = m.cell(c)[T.node[f][k]];
            const auto& cells = byKey.at(faceKey(v, T.faceSize[f]));
            const std::int32_t d = nb[m.cellOffset[c] + f];
            if (cells.size() == 1) {
                EXPECT_EQ(d, -1) << "cell " << c << " face " << f;
                ++boundary;
            } else {
                ASSERT_EQ(cells.size(), 2u);
                EXPECT_EQ(d, cells[0] == static_cast<std::int32_t>(c) ? cells[1] : cells[0]) << "cell " << c << " face " << f;
                ++internal;
            }
        }
    }
    EXPECT_EQ(boundary, m.boundaryFaces.size());
    EXPECT_GT(internal, 0u);
}

} // namespace

TEST(FaceNeighbours, MatchesAMapOfAllFaces)
{
    {
        const Surface s = test::quadCube(2, 1.0, true); // hexes + prisms + pyramids + tets
        expectMatchesTheMap(buildHybridMesh(s, test::extrude(s, {0.05, 0.1}, false), CoreOptions{}));
    }
    {
        const Surface s = test::icosphere(2);
        CoreOptions o;
        o.farfield.kind = FarfieldOptions::Kind::Box;
        o.farfield.padding = 1.0;
        expectMatchesTheMap(buildHybridMesh(s, test::extrude(s, {0.05}, true), o));
    }
}

TEST(FaceNeighbours, AFaceOnThreeCellsIsReported)
{
    HybridMesh m;
    m.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0, 0, -1}, {1, 1, 1}};
    const std::int32_t a[4] = {0, 1, 2, 3}, b[4] = {0, 2, 1, 4}, c[4] = {0, 1, 2, 5};
    m.addCell(CellType::Tet, a, kCoreRegion);
    m.addCell(CellType::Tet, b, kCoreRegion);
    m.addCell(CellType::Tet, c, kCoreRegion);
    std::int64_t shared3 = -1;
    const std::vector<std::int32_t> nb = faceNeighbours(m, &shared3);
    EXPECT_GE(shared3, 0);
    EXPECT_LT(shared3, 3);
    // the shared face (0 1 2) is local face 0 of no particular cell; it is -1 on every cell that has it
    for (std::size_t k = 0; k < 3; ++k) {
        const CellFaceTable& T = cellFaces(CellType::Tet);
        for (int f = 0; f < T.numFaces; ++f) {
            std::int32_t v[4];
            for (int i = 0; i < 3; ++i) v[i] = m.cell(k)[T.node[f][i]];
            if (faceKey(v, 3) == faceKey(a, 3)) EXPECT_EQ(nb[m.cellOffset[k] + f], -1);
        }
    }
}

TEST(FaceNeighbours, ATriangleOnAQuadIsNotItsNeighbour)
{
    // a tet standing on half of a hex's top quad: three of the quad's nodes, not one of the hex's faces
    HybridMesh m;
    m.points = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}, {0.3, 0.3, 2}};
    const std::int32_t hex[8] = {0, 1, 2, 3, 4, 5, 6, 7}, tet[4] = {4, 5, 6, 8};
    m.addCell(CellType::Hex, hex, kCoreRegion);
    m.addCell(CellType::Tet, tet, kCoreRegion);
    const std::vector<std::int32_t> nb = faceNeighbours(m);
    for (std::size_t c = 0; c < 2; ++c)
        for (int f = 0; f < cellFaces(m.cellType[c]).numFaces; ++f) EXPECT_EQ(nb[m.cellOffset[c] + f], -1) << c << " " << f;
}
