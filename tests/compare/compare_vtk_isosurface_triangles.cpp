// Tessera's VTK mode (TSR_AMBIGUOUS_VTK) gives vtkFlyingEdges3D's triangles:
// the same set, up to order, on
//  - Marschner–Lobb 64³ at 0.5, seeded uniform noise (32³, every case of
//    the table), and seeded integer noise (values 0..4, iso on sample
//    values, so crossings meet at samples and zero-area triangles appear);
//  - `compare_vtk_isosurface_triangles heart`: a real CT scan (heart.vtk,
//    32x32x12 u8, Debian's mayavi2; exit 77 when absent, ./scripts/test
//    fetches it and sets TSR_REAL_DATA_ROOT) at integer iso-values (ties
//    with u8 samples) and half-integer ones.
// A vertex is named by the Tessera vertex at its position (coincident ones,
// where crossings meet at a sample, share a name), VTK's float points by the
// nearest Tessera vertex, which must lie within 1e-5 voxel: VTK rounds its
// points to float and its arithmetic differs from Tessera's double in the
// last float bits (the largest distance is printed; coordinates stay below
// 64 voxels, where a float ulp is 3.8e-6). Where a sample lies within about
// 1e-5 of iso its crossings
// are that close to each other and to the sample; those points are counted
// as ambiguous and named by the nearest (a wrong choice could only make the
// sets differ). A triangle is its three names rotated to start at the
// smallest, winding kept. The other face rules are
// reported beside it: separate-above has VTK's loops with Tessera's
// diagonals, join-above other loops.
#include "compare_common.hpp"

#include <vtkCellArray.h>
#include <vtkFlyingEdges3D.h>
#include <vtkFloatArray.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkSMPTools.h>

#include <cstdint>
#include <cstring>
#include <string>
#include <unordered_map>

namespace {

using Triangle = std::array<uint32_t, 3>;
using Point = std::array<double, 3>;

// A triangle with its smallest vertex first, winding kept.
Triangle canonical(Triangle t) {
    const size_t m = static_cast<size_t>(std::min_element(t.begin(), t.end()) - t.begin());
    std::rotate(t.begin(), t.begin() + static_cast<std::ptrdiff_t>(m), t.end());
    return t;
}

std::vector<Triangle> sorted(std::vector<Triangle> t) {
    std::sort(t.begin(), t.end());
    return t;
}

// Names positions by Tessera's vertices: exact positions to names, and a
// hash grid of 1e-4 voxel cells to find the name within `kTolerance`.
class Names {
  public:
    static constexpr double kTolerance = 1e-5;
    static constexpr double kCell = 1e-4;

    // The name of one of Tessera's positions (exact).
    uint32_t add(const Point& p) {
        auto it = exact_.find(p);
        if (it != exact_.end()) return it->second;
        const uint32_t id = static_cast<uint32_t>(points_.size());
        exact_.emplace(p, id);
        points_.push_back(p);
        grid_[cell(p)].push_back(id);
        return id;
    }

    // The name of the Tessera position nearest to `p` within the
    // tolerance; counts points with none (named UINT32_MAX) or several.
    uint32_t find(const Point& p) {
        // The cells the tolerance box around p touches (usually one).
        const auto lo = cell({p[0] - kTolerance, p[1] - kTolerance, p[2] - kTolerance});
        const auto hi = cell({p[0] + kTolerance, p[1] + kTolerance, p[2] + kTolerance});
        uint32_t best = UINT32_MAX;
        double best_d = kTolerance;
        int within = 0;
        for (long long x = lo[0]; x <= hi[0]; ++x) {
            for (long long y = lo[1]; y <= hi[1]; ++y) {
                for (long long z = lo[2]; z <= hi[2]; ++z) {
                    auto it = grid_.find({x, y, z});
                    if (it == grid_.end()) continue;
                    for (uint32_t id : it->second) {
                        double d = 0.0;
                        for (size_t a = 0; a < 3; ++a) {
                            d = std::max(d, std::fabs(points_[id][a] - p[a]));
                        }
                        if (d <= kTolerance) {
                            ++within;
                            if (d <= best_d) {
                                best_d = d;
                                best = id;
                            }
                        }
                    }
                }
            }
        }
        if (within > 0) farthest = std::max(farthest, best_d);
        unmatched += within == 0;
        ambiguous += within > 1;
        return best;
    }

    size_t unmatched = 0, ambiguous = 0;
    double farthest = 0.0;  // the largest distance to a match

  private:
    static std::array<long long, 3> cell(const Point& p) {
        return {static_cast<long long>(std::floor(p[0] / kCell)),
                static_cast<long long>(std::floor(p[1] / kCell)),
                static_cast<long long>(std::floor(p[2] / kCell))};
    }
    // Hashes three 64-bit words (a position's bits or a cell's indices).
    struct Hash {
        template <class T>
        size_t operator()(const std::array<T, 3>& a) const {
            uint64_t h = 0;
            for (const T& x : a) {
                uint64_t w = 0;
                std::memcpy(&w, &x, sizeof w);
                h = (h ^ w) * 0x9e3779b97f4a7c15ull;
                h ^= h >> 32;
            }
            h = (h ^ (h >> 30)) * 0xbf58476d1ce4e5b9ull;
            return static_cast<size_t>(h ^ (h >> 31));
        }
    };
    std::unordered_map<Point, uint32_t, Hash> exact_;
    std::vector<Point> points_;
    std::unordered_map<std::array<long long, 3>, std::vector<uint32_t>, Hash> grid_;
};

// A volume's samples on the unit grid (origin 0, spacing 1).
struct Samples {
    std::array<size_t, 3> dims{};
    std::vector<float> values;
};

// vtkFlyingEdges3D's triangles as corner positions, in its order.
std::vector<std::array<Point, 3>> vtk_triangles(const Samples& s, double iso) {
    vtkNew<vtkImageData> img;
    img->SetDimensions(static_cast<int>(s.dims[0]), static_cast<int>(s.dims[1]),
                       static_cast<int>(s.dims[2]));
    vtkNew<vtkFloatArray> a;
    a->SetNumberOfValues(static_cast<vtkIdType>(s.values.size()));
    std::copy(s.values.begin(), s.values.end(), a->GetPointer(0));
    img->GetPointData()->SetScalars(a);
    vtkNew<vtkFlyingEdges3D> fe;
    fe->SetInputData(img);
    fe->SetValue(0, iso);
    fe->ComputeNormalsOff();
    fe->ComputeScalarsOff();
    fe->Update();
    vtkPolyData* pd = fe->GetOutput();
    std::vector<std::array<Point, 3>> out;
    vtkCellArray* polys = pd->GetPolys();
    polys->InitTraversal();
    vtkIdType n = 0;
    const vtkIdType* ids = nullptr;
    while (polys->GetNextCell(n, ids)) {
        if (n != 3) {
            std::fprintf(stderr, "vtkFlyingEdges3D produced a %lld-gon\n", static_cast<long long>(n));
            std::exit(1);
        }
        std::array<Point, 3> t{};
        for (size_t k = 0; k < 3; ++k) pd->GetPoint(ids[k], t[k].data());
        out.push_back(t);
    }
    return out;
}

// Triangles given by positions, named by `names`.
std::vector<Triangle> named(const std::vector<std::array<Point, 3>>& triangles, Names& names) {
    std::vector<Triangle> out;
    for (const auto& t : triangles) {
        out.push_back(canonical({names.find(t[0]), names.find(t[1]), names.find(t[2])}));
    }
    return sorted(out);
}

std::vector<Triangle> tessera_triangles(const Samples& s, double iso, uint32_t rule,
                                        Names& names) {
    tsr_isosurface_options options = tsr_isosurface_options_default();
    options.ambiguous_faces = rule;
    options.normals = 0;
    const double origin[3] = {0, 0, 0}, spacing[3] = {1, 1, 1};
    tsr_surface* surface = nullptr;
    check_status(tsr_isosurface_samples(s.dims.data(), origin, spacing, s.values.data(), iso, 0,
                                        nullptr, nullptr, &options, &surface),
                 "tsr_isosurface_samples");
    size_t nv = 0, nf = 0, ni = 0;
    check_status(tsr_surface_counts(surface, &nv, &nf, &ni), "tsr_surface_counts");
    const double* pos = nullptr;
    const size_t* off = nullptr;
    const uint32_t* idx = nullptr;
    check_status(tsr_surface_arrays(surface, &pos, &off, &idx, nullptr), "tsr_surface_arrays");
    std::vector<Triangle> out;
    for (size_t f = 0; f < nf; ++f) {
        Triangle t{};
        for (size_t k = 0; k < 3; ++k) {
            const double* p = pos + 3 * idx[3 * f + k];
            t[k] = names.add({p[0], p[1], p[2]});
        }
        out.push_back(canonical(t));
    }
    tsr_surface_free(surface);
    return sorted(out);
}

// Triangles two sorted multisets share.
size_t common(const std::vector<Triangle>& a, const std::vector<Triangle>& b) {
    std::vector<Triangle> both;
    std::set_intersection(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(both));
    return both.size();
}

size_t zero_area(const std::vector<Triangle>& t) {
    size_t n = 0;
    for (const auto& x : t) n += x[0] == x[1] || x[1] == x[2] || x[0] == x[2];
    return n;
}

// The check: VTK mode's triangles equal vtkFlyingEdges3D's; the other
// rules' overlap is reported.
void compare(const char* label, const Samples& s, double iso) {
    size_t at_iso = 0;
    for (float v : s.values) at_iso += v == iso;
    Names names;
    const auto mine = tessera_triangles(s, iso, TSR_AMBIGUOUS_VTK, names);
    const auto vtk_points = vtk_triangles(s, iso);
    const auto vtk = named(vtk_points, names);
    const size_t shared = common(vtk, mine);
    std::printf("%s, iso %g (%zu samples at iso): vtkFlyingEdges3D %zu triangles (%zu zero-area), "
                "Tessera VTK mode %zu, %zu in common; VTK points with no Tessera vertex within "
                "%g: %zu, with several: %zu, farthest match %.3g\n",
                label, iso, at_iso, vtk.size(), zero_area(vtk), mine.size(), shared,
                Names::kTolerance, names.unmatched, names.ambiguous, names.farthest);
    for (uint32_t rule : {TSR_AMBIGUOUS_SEPARATE_ABOVE, TSR_AMBIGUOUS_JOIN_ABOVE}) {
        Names other_names;
        const auto other = tessera_triangles(s, iso, rule, other_names);
        const auto vtk_named = named(vtk_points, other_names);
        std::printf("  %s: %zu triangles, %.1f %% of VTK's in common\n",
                    rule == TSR_AMBIGUOUS_SEPARATE_ABOVE ? "separate-above" : "join-above",
                    other.size(), 100.0 * static_cast<double>(common(vtk_named, other)) /
                                      static_cast<double>(std::max<size_t>(vtk.size(), 1)));
    }
    expect(!vtk.empty(), "the level crosses the volume");
    expect(names.unmatched == 0, "every VTK point is within 1e-5 voxel of a Tessera vertex");
    expect(mine == vtk, "the same triangle set as vtkFlyingEdges3D (positions and winding)");
}

uint64_t splitmix(uint64_t& state) {
    state += 0x9e3779b97f4a7c15ull;
    uint64_t z = state;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
}

Samples noise(size_t n, uint64_t seed, int levels) {
    Samples s;
    s.dims = {n, n, n};
    uint64_t state = seed;
    for (size_t i = 0; i < n * n * n; ++i) {
        const double u = static_cast<double>(splitmix(state) >> 11) / 9007199254740992.0;
        s.values.push_back(levels > 0 ? std::floor(static_cast<float>(u * levels))
                                      : static_cast<float>(u));
    }
    return s;
}

Samples from_grid(const tsr_grid* g) {
    Samples s;
    const float* v = nullptr;
    size_t count = 0;
    check_status(tsr_grid_dims(g, s.dims.data()), "tsr_grid_dims");
    check_status(tsr_grid_values(g, &v, &count), "tsr_grid_values");
    s.values.assign(v, v + count);
    return s;
}

int finish() {
    std::printf("%s: %d failure(s)\n", failures ? "FAILED" : "passed", failures);
    return failures ? 1 : 0;
}

int heart() {
    const char* rel = "/usr/share/doc/mayavi2/examples/mayavi/data/heart.vtk";
    std::string path = rel;
    if (const char* root = std::getenv("TSR_REAL_DATA_ROOT")) path = std::string(root) + rel;
    tsr_grid* g = nullptr;
    if (tsr_grid_load(path.c_str(), &g) != TSR_OK) {
        std::printf("skipped: %s not readable (%s)\n", path.c_str(), tsr_last_error_message());
        return 77;
    }
    const Samples s = from_grid(g);
    tsr_grid_free(g);
    for (double iso : {20.0, 60.0, 60.5, 100.0, 127.5, 128.0, 200.0}) {
        compare("CT heart 32x32x12", s, iso);
    }
    return finish();
}

}  // namespace

int main(int argc, char** argv) {
    vtkSMPTools::Initialize(2);
    if (argc > 1 && std::string(argv[1]) == "heart") return heart();
    tsr_grid* ml = nullptr;
    check_status(tsr_grid_create_marschner_lobb(64, &ml), "tsr_grid_create_marschner_lobb");
    compare("Marschner-Lobb 64^3", from_grid(ml), 0.5);
    tsr_grid_free(ml);
    for (uint64_t seed : {1, 2}) compare("uniform noise 32^3", noise(32, seed, 0), 0.5);
    const Samples levels = noise(32, 3, 5);
    for (double iso : {1.0, 2.0, 3.5}) compare("integer noise 0..4, 32^3", levels, iso);
    return finish();
}
