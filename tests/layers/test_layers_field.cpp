// eikomesh tests — the layers stage on the real distance field (computeDistanceField) of the
// public netgen models fichera_netgen.stl (re-entrant corner) and lshape3d_netgen.stl (re-entrant
// edge), both sides; h1 far below the voxel. Skips when ../shared/data is absent.
// SPDX-License-Identifier: AGPL-3.0-or-later
#include "SharedData.h"

#include "field/DistanceField.h"
#include "io/SurfaceIO.h"
#include "layers/Layers.h"
#include "quality/CellGeometry.h"
#include "surface/SelfIntersection.h"

#include <gtest/gtest.h>

using namespace eiko;

namespace {

void growAndCheck(const std::string& path, Side side)
{
    const Surface s = readSurface(path);
    const double diag = s.diagonal();
    LayerOptions o;
    o.layers = 10;
    o.growth = 1.2;
    o.firstHeight = diag / 1000; // ≈ 1/5 voxel
    o.side = side;
    const double T = layerDistances(o).back();
    FieldOptions fo;
    fo.voxel = diag / 200;
    fo.band = T + 4 * fo.voxel;
    fo.side = side;
    const DistanceField f = computeDistanceField(s, fo);
    const LayerStack st = growLayers(s, f, o);
    ASSERT_EQ(st.cells.numCells(), s.numFaces() * 10);
    std::size_t invalid = 0;
    double vol = 0;
    for (std::size_t c = 0; c < st.cells.numCells(); ++c) {
        const std::int32_t* n = st.cells.cell(c);
        auto pt = [&](int i) -> const Vec3& { return st.points[n[i]]; };
        double det[8], sc[8];
        const int nc = cornerJacobians(st.cells.cellType[c], pt, det, sc);
        for (int k = 0; k < nc; ++k)
            if (!(det[k] > 0)) {
                ++invalid;
                break;
            }
        vol += cellVolume(st.cells.cellType[c], pt);
    }
    EXPECT_EQ(invalid, 0u);
    EXPECT_TRUE(findSelfIntersections(st.core).pairs.empty());
    // no overlap, no gap: layers + core = fluid volume
    const double V = s.signedVolume();
    if (side == Side::In) EXPECT_NEAR(vol + st.core.signedVolume(), V, 1e-9 * V);
    else EXPECT_NEAR(-st.core.signedVolume(), V + vol, 1e-9 * V);
    // first layer at arc length h1 where the thickness is not limited: the chord |x1 - x0| is at
    // most h1 and, the path being nearly straight over h1 ≈ voxel/5, within 0.1% of it
    std::size_t checked = 0;
    for (std::size_t i = 0; i < s.numPoints(); ++i) {
        if (st.nodeThicknessRatio[i] != 1.0) continue;
        const double chord = (st.points[s.numPoints() + i] - s.points[i]).norm();
        EXPECT_LE(chord, o.firstHeight * (1 + 1e-9));
        EXPECT_GE(chord, o.firstHeight * (1 - 1e-3));
        ++checked;
    }
    EXPECT_GT(checked, s.numPoints() / 4);
    EXPECT_GT(st.thicknessReached, 0.5);
}

} // namespace

TEST(LayersRealField, FicheraBothSides)
{
    EIKO_REQUIRE_SHARED(path, "fichera_netgen.stl");
    growAndCheck(path, Side::In);
    growAndCheck(path, Side::Out);
}

TEST(LayersRealField, LShapeBothSides)
{
    EIKO_REQUIRE_SHARED(path, "lshape3d_netgen.stl");
    growAndCheck(path, Side::In);
    growAndCheck(path, Side::Out);
}
