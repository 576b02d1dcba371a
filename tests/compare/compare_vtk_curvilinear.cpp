// compare_vtk_curvilinear: Tessera's curvilinear grid (tessera::CurvilinearGrid:
// point location by Newton inversion of the cells' trilinear maps, trilinear
// interpolation in parametric space, gradient J^-T grad_xi f) against VTK 9's
// vtkStructuredGrid, located with vtkStaticCellLocator and interpolated by
// vtkHexahedron, on a twisted cylindrical shell sector of 20x16x12 vertices
// (r in [1, 2], theta in [0, 0.75 pi] plus 0.3 z, z in [0, 1.5]) carrying
// f = sin(2x) cos(1.5y) + 0.5 z^2 + 0.3 x y, at 20,000 random points inside
// (random cell, random parametric position) and 20,000 in the bounding box.
//
// What VTK computes (VTK 9.1, Common/DataModel/vtkHexahedron.cxx and
// vtkStaticCellLocator.cxx, checked against the source and by probing):
//  * Cell (i,j,k) of a vtkStructuredGrid is the hexahedron of vertices (i,j,k),
//    (i+1,j,k), (i+1,j+1,k), (i,j+1,k) and the same at k+1, with parametric
//    coordinates (r,s,t) along (i,j,k): the same trilinear map as Tessera's.
//  * FindCell visits the cells listed in the point's bin whose exact bounding
//    box contains the point and returns the first for which EvaluatePosition
//    returns 1: Newton from (0.5, 0.5, 0.5), at most 10 iterations, stopped once
//    every parametric step is below 1e-5 (VTK_HEX_CONVERGED), inside when the
//    result lies in [-1e-6, 1 + 1e-6]^3 (VTK_HEX_OUTSIDE_CELL_TOLERANCE).
//    Tessera stops at steps below 1e-12 (or residuals below 1e-12 of the
//    cell's extent) and accepts [-1e-9, 1 + 1e-9]^3.
//  * The value is sum(weights * samples) and Derivatives() applies J^-1 to the
//    parametric derivatives, both in double.
//
// Tolerances (derived from the data in this test and printed):
//  * Parametric position: Newton converges quadratically, so after VTK's last
//    step (< 1e-5) its error is <= C (1e-5)^2 with C = |J^-1| |x''| / 2, the
//    largest over the cells estimated at their corners and centres (|x''|: the
//    mixed second derivatives of the map, the cell's e, f, g, h terms), and
//    Tessera stops once its residual is below 1e-12 of the cell's extent h, so
//    its error is <= |J^-1| h 1e-12. Asserted:
//    |xi_tsr - xi_vtk| <= dxi = 2 C 1e-10 + |J^-1| h 1e-12.
//  * Values: |tsr - vtk| <= u M + 3 D dxi + 16 2^-53 M, with u = 2^-24
//    (Tessera evaluates in double and rounds to float once), M = max |sample|,
//    D = largest difference of neighbouring samples (each parametric derivative
//    is a convex blend of such differences, so a parametric difference dxi on 3
//    axes moves the value by <= 3 D dxi), dxi the parametric bound above, and
//    VTK's double weighting.
//  * Gradients (per component): u |g| (Tessera's rounding) + G 1e-12 (double
//    evaluation) + 3 dxi (C G + 6 D |J^-1|) (the gradient's change over dxi:
//    J^-T varies by <= C-scaled amounts, grad_xi f by <= 2D per unit of xi),
//    with G = max |gradient|.
//  * Inside/outside: the libraries may disagree only within 1e-6 of a cell of
//    the boundary (VTK's inside tolerance and its unpadded cell boxes, against
//    Tessera's 1e-9): every disagreement must have a parametric distance to the
//    domain's boundary <= 2e-6, measured with the location of the library that
//    found the point.
//  * The test can fail: Tessera's nearest-vertex sampling must differ from VTK's
//    trilinear values by more than 100 times the value bound.
#include <tessera.hpp>

#include <vtkDoubleArray.h>
#include <vtkFloatArray.h>
#include <vtkGenericCell.h>
#include <vtkIdList.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkStaticCellLocator.h>
#include <vtkStructuredGrid.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

namespace {

int failures = 0;

void expect(bool ok, const char* what) {
    std::printf("  [%s] %s\n", ok ? "ok" : "FAIL", what);
    if (!ok) {
        ++failures;
    }
}

using Vec3 = std::array<double, 3>;

constexpr std::array<size_t, 3> kDims = {20, 16, 12};
constexpr std::array<size_t, 3> kCells = {kDims[0] - 1, kDims[1] - 1, kDims[2] - 1};
const double kPi = std::acos(-1.0);

size_t vertex(size_t i, size_t j, size_t k) { return i + kDims[0] * (j + kDims[1] * k); }

Vec3 position(size_t i, size_t j, size_t k) {
    const double r = 1.0 + static_cast<double>(i) / static_cast<double>(kCells[0]);
    const double z = 1.5 * static_cast<double>(k) / static_cast<double>(kCells[2]);
    const double t = 0.75 * kPi * static_cast<double>(j) / static_cast<double>(kCells[1]) + 0.3 * z;
    return {r * std::cos(t), r * std::sin(t), z};
}

double scalar(const Vec3& p) {
    return std::sin(2.0 * p[0]) * std::cos(1.5 * p[1]) + 0.5 * p[2] * p[2] + 0.3 * p[0] * p[1];
}

// Corner n of cell (i,j,k) in Tessera's order: offset (n&1, (n>>1)&1, n>>2).
std::array<Vec3, 8> corners(const std::vector<Vec3>& pts, size_t i, size_t j, size_t k) {
    std::array<Vec3, 8> x{};
    for (size_t n = 0; n < 8; ++n) {
        x[n] = pts[vertex(i + (n & 1), j + ((n >> 1) & 1), k + (n >> 2))];
    }
    return x;
}

Vec3 trilinear_map(const std::array<Vec3, 8>& x, const Vec3& xi) {
    Vec3 p{};
    for (size_t n = 0; n < 8; ++n) {
        double w = 1.0;
        for (size_t a = 0; a < 3; ++a) {
            w *= ((n >> a) & 1) ? xi[a] : 1.0 - xi[a];
        }
        for (size_t a = 0; a < 3; ++a) {
            p[a] += w * x[n][a];
        }
    }
    return p;
}

// Columns dx/dxi_a of the cell's map at xi.
std::array<Vec3, 3> jacobian(const std::array<Vec3, 8>& x, const Vec3& xi) {
    std::array<Vec3, 3> j{};
    for (size_t a = 0; a < 3; ++a) {
        for (size_t n = 0; n < 8; ++n) {
            double w = ((n >> a) & 1) ? 1.0 : -1.0;
            for (size_t b = 0; b < 3; ++b) {
                if (b != a) {
                    w *= ((n >> b) & 1) ? xi[b] : 1.0 - xi[b];
                }
            }
            for (size_t c = 0; c < 3; ++c) {
                j[a][c] += w * x[n][c];
            }
        }
    }
    return j;
}

// |J^-1| in the infinity norm, from the adjugate.
double inverse_norm(const std::array<Vec3, 3>& j) {
    auto cross = [](const Vec3& a, const Vec3& b) {
        return Vec3{a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
    };
    const std::array<Vec3, 3> rows = {cross(j[1], j[2]), cross(j[2], j[0]), cross(j[0], j[1])};
    const double det = j[0][0] * rows[0][0] + j[0][1] * rows[0][1] + j[0][2] * rows[0][2];
    double norm = 0.0;
    for (const Vec3& r : rows) {
        norm = std::max(norm, (std::fabs(r[0]) + std::fabs(r[1]) + std::fabs(r[2])) / std::fabs(det));
    }
    return norm;
}

// Newton's constant C = |J^-1| |x''| / 2 of a cell: |x''| bounds the mixed
// second derivatives (e + h xi_c etc.) by the infinity norms of the cell's
// e, f, g, h terms, times 2 for the symmetric pairs.
double newton_constant(const std::array<Vec3, 8>& x, double& inv_norm) {
    auto diff = [&](size_t a, size_t b, size_t c, size_t d) {
        double m = 0.0;
        for (size_t n = 0; n < 3; ++n) {
            m = std::max(m, std::fabs(x[a][n] - x[b][n] - x[c][n] + x[d][n]));
        }
        return m;
    };
    const double e = diff(3, 2, 1, 0), f = diff(5, 4, 1, 0), g = diff(6, 4, 2, 0);
    double h = 0.0;
    for (size_t n = 0; n < 3; ++n) {
        h = std::max(h, std::fabs(x[7][n] - x[6][n] - x[5][n] + x[4][n] - x[3][n] + x[2][n] + x[1][n] -
                                  x[0][n]));
    }
    inv_norm = 0.0;
    for (size_t n = 0; n < 9; ++n) {
        const Vec3 xi = n < 8 ? Vec3{static_cast<double>(n & 1), static_cast<double>((n >> 1) & 1),
                                     static_cast<double>(n >> 2)}
                              : Vec3{0.5, 0.5, 0.5};
        inv_norm = std::max(inv_norm, inverse_norm(jacobian(x, xi)));
    }
    return 0.5 * inv_norm * 2.0 * (e + f + g + h);
}

// Parametric distance of a located point to the domain's boundary.
double boundary_distance(const std::array<size_t, 3>& cell, const Vec3& xi) {
    double d = 1e300;
    for (size_t a = 0; a < 3; ++a) {
        const double g = static_cast<double>(cell[a]) + xi[a];
        d = std::min({d, std::fabs(g), std::fabs(static_cast<double>(kCells[a]) - g)});
    }
    return d;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

} // namespace

int main() {
    std::printf("Tessera %s vs VTK vtkStructuredGrid + vtkStaticCellLocator + vtkHexahedron\n",
                tessera::version().c_str());

    // --- The grid, in both libraries.
    std::vector<Vec3> pts;
    std::vector<float> vals;
    for (size_t k = 0; k < kDims[2]; ++k) {
        for (size_t j = 0; j < kDims[1]; ++j) {
            for (size_t i = 0; i < kDims[0]; ++i) {
                pts.push_back(position(i, j, k));
                vals.push_back(static_cast<float>(scalar(pts.back())));
            }
        }
    }
    const tessera::CurvilinearGrid grid = tessera::CurvilinearGrid::create(kDims, pts, vals);

    vtkNew<vtkPoints> vpoints;
    vpoints->SetDataTypeToDouble();
    for (const Vec3& p : pts) {
        vpoints->InsertNextPoint(p.data());
    }
    vtkNew<vtkFloatArray> vscalars;
    vscalars->SetName("f");
    for (float v : vals) {
        vscalars->InsertNextValue(v);
    }
    vtkNew<vtkStructuredGrid> sgrid;
    sgrid->SetDimensions(static_cast<int>(kDims[0]), static_cast<int>(kDims[1]), static_cast<int>(kDims[2]));
    sgrid->SetPoints(vpoints);
    sgrid->GetPointData()->SetScalars(vscalars);
    vtkNew<vtkStaticCellLocator> locator;
    locator->SetDataSet(sgrid);
    locator->BuildLocator();

    // --- Data-derived constants.
    double M = 0.0, D = 0.0, C = 0.0, inv_j = 0.0, h = 0.0;
    for (size_t k = 0; k < kDims[2]; ++k) {
        for (size_t j = 0; j < kDims[1]; ++j) {
            for (size_t i = 0; i < kDims[0]; ++i) {
                const double v = vals[vertex(i, j, k)];
                M = std::max(M, std::fabs(v));
                if (i + 1 < kDims[0]) D = std::max(D, std::fabs(vals[vertex(i + 1, j, k)] - v));
                if (j + 1 < kDims[1]) D = std::max(D, std::fabs(vals[vertex(i, j + 1, k)] - v));
                if (k + 1 < kDims[2]) D = std::max(D, std::fabs(vals[vertex(i, j, k + 1)] - v));
                if (i < kCells[0] && j < kCells[1] && k < kCells[2]) {
                    const auto x = corners(pts, i, j, k);
                    double inv = 0.0;
                    C = std::max(C, newton_constant(x, inv));
                    inv_j = std::max(inv_j, inv);
                    for (size_t a = 0; a < 3; ++a) {
                        double lo = x[0][a], hi = x[0][a];
                        for (const Vec3& p : x) {
                            lo = std::min(lo, p[a]);
                            hi = std::max(hi, p[a]);
                        }
                        h = std::max(h, hi - lo);
                    }
                }
            }
        }
    }
    const double u = std::ldexp(1.0, -24);
    const double xi_bound = 2.0 * C * 1e-10 + inv_j * h * 1e-12;
    const double value_bound = u * M + 3.0 * D * xi_bound + 16.0 * std::ldexp(1.0, -53) * M;
    std::printf("grid %zux%zux%zu; M = %.6g, D = %.6g, Newton constant C = %.4g, max |J^-1| = %.4g, "
                "largest cell extent h = %.4g\n",
                kDims[0], kDims[1], kDims[2], M, D, C, inv_j, h);
    std::printf("bounds: |dxi| <= 2C*1e-10 + |J^-1|h*1e-12 = %.3g; |dvalue| <= uM + 3D|dxi| + 16*2^-53*M = %.4g\n",
                xi_bound, value_bound);

    // --- Points: 20,000 inside by construction, 20,000 in the bounding box.
    const size_t n_inside = 20000, n_box = 20000, n = n_inside + n_box;
    std::mt19937_64 rng(0xc0ffee2026ULL);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    std::vector<Vec3> queries;
    queries.reserve(n);
    for (size_t q = 0; q < n_inside; ++q) {
        const size_t i = static_cast<size_t>(rng() % kCells[0]);
        const size_t j = static_cast<size_t>(rng() % kCells[1]);
        const size_t k = static_cast<size_t>(rng() % kCells[2]);
        queries.push_back(trilinear_map(corners(pts, i, j, k), {unit(rng), unit(rng), unit(rng)}));
    }
    const auto box = grid.bounds();
    for (size_t q = 0; q < n_box; ++q) {
        Vec3 p{};
        for (size_t a = 0; a < 3; ++a) {
            p[a] = box[0][a] + (box[1][a] - box[0][a]) * unit(rng);
        }
        queries.push_back(p);
    }

    // --- Tessera.
    const tessera::SampleOptions linear(TSR_RECON_LINEAR, TSR_OUTSIDE_REPORT);
    auto t0 = std::chrono::steady_clock::now();
    const tessera::BatchSamples tsr = grid.sample_batch(queries, linear, true);
    const double t_tsr = seconds_since(t0);
    std::vector<tessera::Location> tsr_loc(n);
    for (size_t q = 0; q < n; ++q) {
        tsr_loc[q] = grid.locate(queries[q]);
    }

    // --- VTK.
    std::vector<double> vtk_val(n, 0.0);
    std::vector<Vec3> vtk_grad(n), vtk_xi(n);
    std::vector<vtkIdType> vtk_cell(n, -1);
    vtkNew<vtkGenericCell> cell;
    t0 = std::chrono::steady_clock::now();
    for (size_t q = 0; q < n; ++q) {
        double p[3] = {queries[q][0], queries[q][1], queries[q][2]};
        double pcoords[3], weights[8];
        const vtkIdType id = locator->FindCell(p, 0.0, cell, pcoords, weights);
        vtk_cell[q] = id;
        if (id < 0) {
            continue;
        }
        double cell_values[8], derivs[3];
        double v = 0.0;
        for (vtkIdType c = 0; c < 8; ++c) {
            cell_values[c] = vscalars->GetValue(cell->GetPointId(c));
            v += weights[c] * cell_values[c];
        }
        cell->Derivatives(0, pcoords, cell_values, 1, derivs);
        vtk_val[q] = v;
        vtk_grad[q] = {derivs[0], derivs[1], derivs[2]};
        vtk_xi[q] = {pcoords[0], pcoords[1], pcoords[2]};
    }
    const double t_vtk = seconds_since(t0);

    // --- Classification.
    size_t tsr_in = 0, vtk_in = 0, tsr_in_a = 0, vtk_in_a = 0, disagree = 0, disagree_far = 0;
    double worst_disagree = 0.0;
    for (size_t q = 0; q < n; ++q) {
        const bool a = tsr.inside[q] != 0, b = vtk_cell[q] >= 0;
        tsr_in += a;
        vtk_in += b;
        if (q < n_inside) {
            tsr_in_a += a;
            vtk_in_a += b;
        }
        if (a != b) {
            ++disagree;
            double d = 0.0;
            if (a) {
                d = boundary_distance(tsr_loc[q].cell, tsr_loc[q].alpha);
            } else {
                const auto id = static_cast<size_t>(vtk_cell[q]);
                const std::array<size_t, 3> c = {id % kCells[0], (id / kCells[0]) % kCells[1],
                                                 id / (kCells[0] * kCells[1])};
                d = boundary_distance(c, vtk_xi[q]);
            }
            worst_disagree = std::max(worst_disagree, d);
            disagree_far += d > 2e-6;
        }
    }
    std::printf("\ninside: tessera %zu, vtk %zu of %zu (constructed inside: tessera %zu, vtk %zu of %zu)\n",
                tsr_in, vtk_in, n, tsr_in_a, vtk_in_a, n_inside);
    std::printf("classification disagreements: %zu, largest parametric distance to the boundary %.3g\n",
                disagree, worst_disagree);
    expect(tsr_in_a == n_inside && vtk_in_a == n_inside, "every constructed-inside point is found by both");
    expect(disagree_far == 0, "inside/outside agree except within 2e-6 of a cell of the boundary");
    expect(tsr_in - tsr_in_a > n_box / 4 && tsr_in - tsr_in_a < n_box,
           "the bounding-box points are a mix of inside and outside");

    // --- Values, parametric positions and gradients where both located the point.
    double max_dv = 0.0, max_dxi = 0.0, max_dg_ratio = 0.0, max_model = 0.0, G = 0.0;
    size_t compared = 0, other_cell = 0, worst = 0;
    for (size_t q = 0; q < n; ++q) {
        if (vtk_cell[q] >= 0) {
            G = std::max({G, std::fabs(vtk_grad[q][0]), std::fabs(vtk_grad[q][1]), std::fabs(vtk_grad[q][2])});
        }
    }
    for (size_t q = 0; q < n; ++q) {
        if (!(tsr.inside[q] && vtk_cell[q] >= 0)) {
            continue;
        }
        ++compared;
        const double dv = std::fabs(static_cast<double>(tsr.values[q]) - vtk_val[q]);
        if (dv > max_dv) {
            max_dv = dv;
            worst = q;
        }
        const auto id = static_cast<size_t>(vtk_cell[q]);
        const std::array<size_t, 3> c = {id % kCells[0], (id / kCells[0]) % kCells[1], id / (kCells[0] * kCells[1])};
        if (c != tsr_loc[q].cell) {
            ++other_cell;
            continue;
        }
        for (size_t a = 0; a < 3; ++a) {
            max_dxi = std::max(max_dxi, std::fabs(tsr_loc[q].alpha[a] - vtk_xi[q][a]));
        }
        // Model check: Tessera's value is the double trilinear value at its xi, rounded once.
        double exact = 0.0;
        for (size_t nn = 0; nn < 8; ++nn) {
            double w = 1.0;
            for (size_t a = 0; a < 3; ++a) {
                w *= ((nn >> a) & 1) ? tsr_loc[q].alpha[a] : 1.0 - tsr_loc[q].alpha[a];
            }
            exact += w * vals[vertex(c[0] + (nn & 1), c[1] + ((nn >> 1) & 1), c[2] + (nn >> 2))];
        }
        max_model = std::max(max_model, std::fabs(static_cast<double>(tsr.values[q]) - exact) / std::max(std::fabs(exact), 1e-300));
        for (size_t a = 0; a < 3; ++a) {
            const double g = vtk_grad[q][a];
            const double bound = u * std::fabs(g) + 1e-12 * G + 3.0 * xi_bound * (C * G + 6.0 * D * inv_j);
            max_dg_ratio = std::max(max_dg_ratio, std::fabs(static_cast<double>(tsr.gradients[q][a]) - g) / bound);
        }
    }
    std::printf("\n%zu points located by both (%zu in different cells, i.e. on shared faces)\n", compared,
                other_cell);
    std::printf("values: max |tessera - vtk| = %.4g (point %zu: %.9g vs %.17g), bound %.4g\n", max_dv, worst,
                static_cast<double>(tsr.values[worst]), vtk_val[worst], value_bound);
    std::printf("parametric: max |xi_tessera - xi_vtk| = %.3g, bound %.3g\n", max_dxi, xi_bound);
    // Allowed: u for the rounding to float, 2^-50 for the double evaluations.
    const double model_bound = u + std::ldexp(1.0, -50);
    std::printf("model: max |tessera - trilinear(double) at its xi| / |value| = %.4g (allowed u + 2^-50 = %.4g)\n",
                max_model, model_bound);
    std::printf("gradients: max |tessera - vtk| / bound = %.3g (G = %.4g)\n", max_dg_ratio, G);
    expect(compared > n_inside && other_cell == 0, "both locate the points in the same cells");
    expect(max_dxi <= xi_bound, "parametric positions agree within 2C*1e-10 + |J^-1|h*1e-12");
    expect(max_dv <= value_bound, "values agree within uM + 3D|dxi| + 16*2^-53*M");
    expect(max_model <= model_bound, "Tessera's value is the double trilinear value rounded once to float");
    expect(max_dg_ratio <= 1.0, "gradients agree within u|g| + 1e-12 G + 3|dxi|(C G + 6 D |J^-1|)");

    // --- Negative control: nearest-vertex sampling must not pass as trilinear.
    const tessera::BatchSamples near = grid.sample_batch(queries, tessera::SampleOptions(TSR_RECON_NEAREST, TSR_OUTSIDE_REPORT));
    double near_max = 0.0;
    for (size_t q = 0; q < n; ++q) {
        if (near.inside[q] && vtk_cell[q] >= 0) {
            near_max = std::max(near_max, std::fabs(static_cast<double>(near.values[q]) - vtk_val[q]));
        }
    }
    std::printf("\nnegative control: max |nearest - vtk trilinear| = %.4g\n", near_max);
    expect(near_max > 100.0 * value_bound, "nearest sampling differs from trilinear by > 100x the bound");

    std::printf("\ntiming (informational, %zu points, located and sampled with gradients): tessera batch "
                "%.2f ms on %u threads, vtk FindCell + interpolation %.2f ms (1 thread)\n",
                n, 1e3 * t_tsr, tessera::num_threads(), 1e3 * t_vtk);
    std::printf("\n%s: %d failure(s)\n", failures ? "FAILED" : "PASSED", failures);
    return failures ? 1 : 0;
}
