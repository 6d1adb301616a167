// eikomesh tests — analytic fixtures for the layers stage: surfaces (icosphere, unions of grid cells)
// and a grid-sampled signed distance that behaves like the real field (gradient by central
// differences at the grid points, trilinear interpolation of φ and ∇φ).
// SPDX-License-Identifier: AGPL-3.0-or-later
#pragma once

#include "layers/Layers.h"
#include "surface/Surface.h"
#include "surface/Primitives.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <memory>
#include <vector>

namespace eiko::test {

/// Signed distance of an axis-aligned box [lo, hi] (exact, negative inside).
inline double sdBox(const Vec3& p, const Vec3& lo, const Vec3& hi)
{
    const Vec3 c = 0.5 * (lo + hi), h = 0.5 * (hi - lo);
    const Vec3 q = (p - c).cwiseAbs() - h;
    return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
}

/// φ sampled on a dense grid of spacing h over [lo, hi]; a FieldSampler that returns false outside.
struct GridField {
    Vec3 lo;
    double h = 0;
    int n[3] = {0, 0, 0};
    std::vector<double> phi;
    std::vector<Vec3> grad;

    GridField(const std::function<double(const Vec3&)>& f, const Vec3& lo_, const Vec3& hi_, double h_)
        : lo(lo_), h(h_)
    {
        for (int a = 0; a < 3; ++a) n[a] = int(std::ceil((hi_[a] - lo_[a]) / h)) + 1;
        phi.resize(std::size_t(n[0]) * n[1] * n[2]);
        grad.assign(phi.size(), Vec3::Zero());
        for (int k = 0; k < n[2]; ++k)
            for (int j = 0; j < n[1]; ++j)
                for (int i = 0; i < n[0]; ++i) phi[idx(i, j, k)] = f(lo + h * Vec3(i, j, k));
        for (int k = 1; k + 1 < n[2]; ++k)
            for (int j = 1; j + 1 < n[1]; ++j)
                for (int i = 1; i + 1 < n[0]; ++i)
                    grad[idx(i, j, k)] = Vec3(phi[idx(i + 1, j, k)] - phi[idx(i - 1, j, k)],
                                              phi[idx(i, j + 1, k)] - phi[idx(i, j - 1, k)],
                                              phi[idx(i, j, k + 1)] - phi[idx(i, j, k - 1)]) / (2 * h);
    }
    std::size_t idx(int i, int j, int k) const { return (std::size_t(k) * n[1] + j) * n[0] + i; }

    bool sample(const Vec3& p, double& f, Vec3& g) const
    {
        const Vec3 u = (p - lo) / h;
        const int i = int(std::floor(u.x())), j = int(std::floor(u.y())), k = int(std::floor(u.z()));
        if (i < 1 || j < 1 || k < 1 || i + 2 >= n[0] || j + 2 >= n[1] || k + 2 >= n[2]) return false;
        const double fx = u.x() - i, fy = u.y() - j, fz = u.z() - k;
        f = 0;
        g.setZero();
        for (int c = 0; c < 8; ++c) {
            const int a = c & 1, b = (c >> 1) & 1, d = (c >> 2) & 1;
            const double w = (a ? fx : 1 - fx) * (b ? fy : 1 - fy) * (d ? fz : 1 - fz);
            f += w * phi[idx(i + a, j + b, k + d)];
            g += w * grad[idx(i + a, j + b, k + d)];
        }
        return true;
    }
    FieldSampler sampler() const
    {
        return [this](const Vec3& p, double& f, Vec3& g) { return sample(p, f, g); };
    }
};

/// Icosphere of radius r (outward), `levels` midpoint subdivisions projected onto the sphere.
inline Surface icosphere(double r, int levels) { return eiko::icosphere(levels, r); }

/// Boundary of a union of grid cells (cell (i,j,k) of size h at lo + h (i,j,k) is solid when
/// solid(i,j,k)); outward quads, or triangles (each quad split along alternating diagonals).
/// patchOf(outward normal axis*2+(positive?1:0), face centre) picks a patch index (default 0).
inline Surface voxelSurface(int nx, int ny, int nz, double h, const Vec3& lo,
                            const std::function<bool(int, int, int)>& solid, bool triangles,
                            const std::function<int(int, const Vec3&)>& patchOf = {},
                            std::vector<std::string> patchNames = {"wall"})
{
    Surface s;
    std::map<std::array<int, 3>, int> ids;
    auto pid = [&](int i, int j, int k) {
        auto it = ids.find({i, j, k});
        if (it != ids.end()) return it->second;
        s.points.push_back(lo + h * Vec3(i, j, k));
        return ids[{i, j, k}] = int(s.points.size()) - 1;
    };
    auto in = [&](int i, int j, int k) {
        return i >= 0 && j >= 0 && k >= 0 && i < nx && j < ny && k < nz && solid(i, j, k);
    };
    for (int k = 0; k < nz; ++k)
        for (int j = 0; j < ny; ++j)
            for (int i = 0; i < nx; ++i) {
                if (!in(i, j, k)) continue;
                for (int ax = 0; ax < 3; ++ax)
                    for (int sgn = 0; sgn < 2; ++sgn) {
                        int d[3] = {0, 0, 0};
                        d[ax] = sgn ? 1 : -1;
                        if (in(i + d[0], j + d[1], k + d[2])) continue;
                        // face corners in the plane, counter-clockwise seen from outside
                        const int u = (ax + 1) % 3, w = (ax + 2) % 3;
                        int c[4][3];
                        const int base[3] = {i, j, k};
                        const int du[4] = {0, 1, 1, 0}, dw[4] = {0, 0, 1, 1};
                        for (int q = 0; q < 4; ++q) {
                            for (int a = 0; a < 3; ++a) c[q][a] = base[a];
                            c[q][ax] += sgn;
                            c[q][u] += du[q];
                            c[q][w] += dw[q];
                        }
                        int v[4];
                        for (int q = 0; q < 4; ++q) v[q] = pid(c[q][0], c[q][1], c[q][2]);
                        if (!sgn) std::swap(v[1], v[3]); // (u, w, ax) is right-handed: +ax side is CCW
                        Vec3 ctr = Vec3::Zero();
                        for (int q = 0; q < 4; ++q) ctr += s.points[v[q]] / 4;
                        const int patch = patchOf ? patchOf(ax * 2 + sgn, ctr) : 0;
                        if (triangles) {
                            if ((i + j + k) % 2) {
                                s.faces.push_back({v[0], v[1], v[2], -1});
                                s.faces.push_back({v[0], v[2], v[3], -1});
                            } else {
                                s.faces.push_back({v[0], v[1], v[3], -1});
                                s.faces.push_back({v[1], v[2], v[3], -1});
                            }
                            s.facePatch.push_back(patch);
                            s.facePatch.push_back(patch);
                        } else {
                            s.faces.push_back({v[0], v[1], v[2], v[3]});
                            s.facePatch.push_back(patch);
                        }
                    }
            }
    s.patchNames = std::move(patchNames);
    s.source = "voxel-fixture";
    return s;
}

} // namespace eiko::test
