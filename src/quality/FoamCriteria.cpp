// eikomesh — checkMesh's aspect ratio and skewness bounds over a whole mesh.
// SPDX-License-Identifier: AGPL-3.0-or-later
#include "quality/FoamCriteria.h"

#include "mesh/FaceNeighbours.h"
#include "quality/CellGeometry.h"
#include "surface/Surface.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>

#include <cmath>
#include <sstream>

namespace eiko {

namespace {

struct Acc {
    std::size_t aspectCells = 0, skewFaces = 0;
    double aspect = 0, skew = 0;
    std::int64_t aspectCell = -1, skewCell = -1;
    int skewFace = 0;
    bool skewBoundary = false;
    std::size_t pyramids = 0, faceTets = 0;
    std::int64_t faceTetsCell = -1;
    int faceTetsFace = -1;
    double pyramid = 0; // the worst inverted one: volume / area^1.5 (negative)
    std::int64_t pyramidCell = -1;
    int pyramidFace = -1;

    void join(const Acc& o)
    {
        aspectCells += o.aspectCells, skewFaces += o.skewFaces, pyramids += o.pyramids;
        if (faceTetsCell < 0 || (o.faceTetsCell >= 0 && o.faceTetsCell < faceTetsCell))
            faceTetsCell = o.faceTetsCell, faceTetsFace = o.faceTetsFace;
        faceTets += o.faceTets;
        if (o.pyramid < pyramid) pyramid = o.pyramid, pyramidCell = o.pyramidCell, pyramidFace = o.pyramidFace;
        if (o.aspect > aspect) aspect = o.aspect, aspectCell = o.aspectCell;
        if (o.skew > skew) skew = o.skew, skewCell = o.skewCell, skewFace = o.skewFace, skewBoundary = o.skewBoundary;
    }
};

} // namespace

FoamCriteria foamCriteria(const HybridMesh& mesh)
{
    const std::vector<std::int32_t> nb = faceNeighbours(mesh);
    auto pointsOf = [&](std::size_t c) {
        const std::int32_t* v = mesh.cell(c);
        return [&mesh, v](int i) { return mesh.points[v[i]]; };
    };
    auto centre = [&](std::size_t c) { return foamCellCentre(mesh.cellType[c], pointsOf(c)); };
    const Acc a = tbb::parallel_reduce(
        tbb::blocked_range<std::size_t>(0, mesh.numCells(), 4096), Acc{},
        [&](const tbb::blocked_range<std::size_t>& r, Acc acc) {
            for (std::size_t c = r.begin(); c != r.end(); ++c) {
                const CellType t = mesh.cellType[c];
                const auto pt = pointsOf(c);
                const double asp = foamCellAspectRatio(t, pt);
                acc.aspectCells += asp > FoamCriteria::kMaxAspect;
                if (asp > acc.aspect) acc.aspect = asp, acc.aspectCell = static_cast<std::int64_t>(c);
                const Vec3 own = centre(c);
                std::array<std::int8_t, 4> fs[6];
                const int nf = cellFaces(t, fs);
                for (int f = 0; f < nf; ++f) {
                    const std::int32_t u = nb[mesh.cellOffset[c] + f];
                    const int m = fs[f][3] >= 0 ? 4 : 3;
                    auto fp = [&](int i) { return pt(fs[f][i]); };
                    Vec3 fcen, farea;
                    foamFaceCentre(m, fp, fcen, farea);
                    // checkFacePyramids, from this cell's side of the face (owner or neighbour alike: the
                    // face's normal out of this cell): (1/3) S_f . (c_f - c_cell) >= -SMALL.
                    const double v = farea.dot(fcen - own) / 3.0;
                    if (v < -1e-15) {
                        ++acc.pyramids;
                        const double rel = v / std::pow(std::max(farea.norm(), 1e-300), 1.5);
                        if (rel < acc.pyramid) acc.pyramid = rel, acc.pyramidCell = static_cast<std::int64_t>(c), acc.pyramidFace = f;
                    }
                    if (u >= 0 && static_cast<std::size_t>(u) < c) continue; // each interior face's skewness once
                    const Vec3 nei = u >= 0 ? centre(static_cast<std::size_t>(u)) : Vec3::Zero();
                    const double s = u >= 0 ? foamFaceSkewness(m, fp, fcen, farea, own, nei)
                                            : foamBoundaryFaceSkewness(m, fp, fcen, farea, own);
                    if (!foamFaceTetsOk(m, fp, fcen, own, u >= 0 ? &nei : nullptr)) {
                        ++acc.faceTets;
                        if (acc.faceTetsCell < 0) acc.faceTetsCell = static_cast<std::int64_t>(c), acc.faceTetsFace = f;
                    }
                    acc.skewFaces += s > FoamCriteria::kMaxSkewness;
                    if (s > acc.skew)
                        acc.skew = s, acc.skewCell = static_cast<std::int64_t>(c), acc.skewFace = f, acc.skewBoundary = u < 0;
                }
            }
            return acc;
        },
        [](Acc x, const Acc& y) {
            x.join(y);
            return x;
        });
    // OpenFOAM's centre of face f (cellFaces order) of cell c; its corners into `corners` when given
    auto faceCentreOf = [&](std::int64_t c, int f, std::array<Vec3, 4>* corners = nullptr, int* size = nullptr) {
        std::array<std::int8_t, 4> fs[6];
        cellFaces(mesh.cellType[std::size_t(c)], fs);
        const auto pt = pointsOf(static_cast<std::size_t>(c));
        const int m = fs[f][3] >= 0 ? 4 : 3;
        auto corner = [&](int i) { return pt(fs[f][i]); };
        if (corners)
            for (int i = 0; i < m; ++i) (*corners)[std::size_t(i)] = corner(i);
        if (size) *size = m;
        Vec3 centre, area;
        foamFaceCentre(m, corner, centre, area);
        return centre;
    };
    FoamCriteria r;
    r.highAspectCells = a.aspectCells, r.skewFaces = a.skewFaces, r.wrongPyramids = a.pyramids;
    if (a.pyramidCell >= 0) {
        r.wrongPyramidCell = a.pyramidCell, r.wrongPyramidFace = a.pyramidFace;
        r.wrongPyramidAt = faceCentreOf(a.pyramidCell, a.pyramidFace);
    }
    r.faceTets = a.faceTets;
    if (a.faceTetsCell >= 0) r.faceTetsAt = faceCentreOf(a.faceTetsCell, a.faceTetsFace);
    r.maxAspect = a.aspect, r.maxSkewness = a.skew;
    if (a.aspectCell >= 0) r.maxAspectAt = centre(static_cast<std::size_t>(a.aspectCell));
    if (a.skewCell >= 0) {
        r.maxSkewnessAt = faceCentreOf(a.skewCell, a.skewFace, &r.maxSkewnessFace, &r.maxSkewnessFaceSize);
        r.maxSkewnessOnBoundary = a.skewBoundary;
    }
    return r;
}

nlohmann::json FoamCriteria::toJson() const
{
    return {{"cells_past_aspect_1000", highAspectCells},
            {"max_aspect", maxAspect},
            {"max_aspect_at", {maxAspectAt.x(), maxAspectAt.y(), maxAspectAt.z()}},
            {"faces_past_skewness_4", skewFaces},
            {"max_skewness", maxSkewness},
            {"max_skewness_at", {maxSkewnessAt.x(), maxSkewnessAt.y(), maxSkewnessAt.z()}},
            {"inverted_face_pyramids", wrongPyramids},
            {"inverted_face_pyramid_at", {wrongPyramidAt.x(), wrongPyramidAt.y(), wrongPyramidAt.z()}},
            {"face_tets_failing", faceTets},
            {"face_tets_failing_at", {faceTetsAt.x(), faceTetsAt.y(), faceTetsAt.z()}}};
}

std::string FoamCriteria::text() const
{
    std::ostringstream s;
    s << (highAspectCells ? "  FAIL " : "  ok   ") << "checkmesh-aspect-ratio-past-1000: " << highAspectCells << "  max "
      << maxAspect << " at " << formatPoint(maxAspectAt) << "\n";
    s << (skewFaces ? "  FAIL " : "  ok   ") << "checkmesh-skewness-past-4: " << skewFaces << "  max " << maxSkewness
      << " at " << formatPoint(maxSkewnessAt) << "\n";
    s << (wrongPyramids ? "  FAIL " : "  ok   ") << "checkmesh-face-pyramids: " << wrongPyramids;
    if (wrongPyramids) s << "  first at " << formatPoint(wrongPyramidAt);
    s << "\n";
    // -allGeometry only: plain checkMesh (and the solvers' finite-volume operators) do not use the tet decomposition
    s << (faceTets ? "  note " : "  ok   ") << "checkmesh-allgeometry-face-tets: " << faceTets;
    if (faceTets) s << "  first at " << formatPoint(faceTetsAt);
    s << "\n";
    return s.str();
}

} // namespace eiko
