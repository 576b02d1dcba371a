// compare_vtk_contours: Tessera's marching squares (tsr_grid_slices through
// tessera::PolygonStack) against VTK 9.1's vtkMarchingSquares and
// vtkFlyingEdges2D on slices of
//
//  * a sampled circle (f = r - |p - c|, 101 x 101, iso 0),
//  * a sampled annulus (f = min(r - r1, r2 - r), 101 x 101, iso 0),
//  * every slice of the Marschner-Lobb volume (41^3, iso 0.5) normal to x,
//    to y and to z (VTK's points mapped to Tessera's (u, v) frame:
//    x -> (y, z), y -> (z, x), z -> (x, y)); vtkFlyingEdges2D on z-slices
//    only: VTK 9.1's places the points of x- and y-normal images in the x-y
//    plane.
//
// Checks, per field and VTK filter:
//  * vertices: the same number, and each VTK point matched one-to-one to a
//    Tessera vertex within 1e-6 of the slice's bounding box (VTK stores float
//    points; both sides interpolate the same edge linearly in double);
//  * segments: VTK's line segments vs the sum of Tessera's polyline edges
//    (closed: n, open: n - 1) -- always equal, since every square gives the
//    same number of segments whichever way its saddle is resolved;
//  * connectivity: the segments as unordered vertex pairs. They agree except
//    in ambiguous squares (corners alternating above/below), which VTK
//    resolves with a fixed case table while Tessera uses the asymptotic
//    decider; the number of ambiguous squares, of those the decider joins,
//    and of those connected differently are printed. Measured: both VTK
//    filters always separate the above corners of an ambiguous square (cut
//    each off on its own), so they differ from Tessera exactly in the squares
//    where the decider joins the above corners (ML 41^3: 516 of 1048
//    ambiguous squares), 2 segments each -- asserted slice by slice.
//  * orientation (vtkMarchingSquares): every segment both share runs the
//    same way in VTK's image frame as in Tessera's (u, v) frame -- reversed
//    on y-normal slices, where VTK's (x, z) is the mirror of Tessera's (z, x).
//    (vtkFlyingEdges2D's segment directions are printed, not checked.)
// No sample of these fields equals the iso-value (checked), where Tessera
// (value > iso is above) and VTK (value >= iso) would differ by convention.
#include <tessera.hpp>

#include <vtkCellArray.h>
#include <vtkFloatArray.h>
#include <vtkFlyingEdges2D.h>
#include <vtkImageData.h>
#include <vtkMarchingSquares.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace {

int checks = 0;
int failures = 0;

void report(bool ok, const std::string& what, const std::string& detail = std::string()) {
    ++checks;
    if (!ok) ++failures;
    std::printf("[%s] %s%s%s\n", ok ? "ok" : "FAIL", what.c_str(), detail.empty() ? "" : " -- ",
                detail.c_str());
}

using P2 = std::array<double, 2>;
using Seg = std::pair<size_t, size_t>;

// The in-plane axes (u, v) of slices normal to `axis`: (u, v, axis) right-handed.
std::array<int, 2> frame(int axis) {
    return axis == 0 ? std::array<int, 2>{1, 2} : axis == 1 ? std::array<int, 2>{2, 0} : std::array<int, 2>{0, 1};
}

Seg unordered(size_t a, size_t b) { return a < b ? Seg{a, b} : Seg{b, a}; }

// One slice's contours as flat vertices and segments.
struct Lines {
    std::vector<P2> points;
    std::vector<Seg> segments;  // directed: first -> second
};

Lines tessera_lines(const tessera::PolygonStack& stack, size_t slice) {
    Lines out;
    for (const tessera::Contour& c : stack.contours(slice)) {
        const size_t base = out.points.size();
        const size_t n = c.points.size();
        out.points.insert(out.points.end(), c.points.begin(), c.points.end());
        for (size_t i = 0; i + 1 < n; ++i) out.segments.push_back({base + i, base + i + 1});
        if (c.closed) out.segments.push_back({base + n - 1, base});
    }
    return out;
}

// VTK's points, mapped to the slice frame of `axis`.
Lines vtk_lines(vtkPolyData* pd, int axis) {
    Lines out;
    const auto fr = frame(axis);
    vtkPoints* pts = pd->GetPoints();
    const vtkIdType n = pts ? pts->GetNumberOfPoints() : 0;
    for (vtkIdType i = 0; i < n; ++i) {
        double p[3];
        pts->GetPoint(i, p);
        out.points.push_back({p[fr[0]], p[fr[1]]});
    }
    vtkCellArray* lines = pd->GetLines();
    vtkIdType npts = 0;
    const vtkIdType* ids = nullptr;
    for (lines->InitTraversal(); lines->GetNextCell(npts, ids);) {
        for (vtkIdType i = 0; i + 1 < npts; ++i) {
            out.segments.push_back({static_cast<size_t>(ids[i]), static_cast<size_t>(ids[i + 1])});
        }
    }
    return out;
}

// Sample (i, j) in the slice frame of slice k normal to `axis`.
float slice_sample(const tessera::Grid& g, int axis, size_t k, size_t i, size_t j) {
    const auto d = g.dims();
    const auto f = frame(axis);
    size_t ijk[3];
    ijk[f[0]] = i;
    ijk[f[1]] = j;
    ijk[axis] = k;
    return g.values().data[ijk[0] + d[0] * (ijk[1] + d[1] * ijk[2])];
}

// Slice k normal to `axis` as a 2D vtkImageData (one sample thick along
// `axis`, float samples, VTK's own x-fastest order).
vtkSmartPointer<vtkImageData> image_of_slice(const tessera::Grid& g, int axis, size_t k) {
    auto d = g.dims();
    auto o = g.origin();
    const auto s = g.spacing();
    const auto v = g.values();
    o[axis] += static_cast<double>(k) * s[axis];
    size_t lo[3] = {0, 0, 0};
    lo[axis] = k;
    d[axis] = 1;
    const auto full = g.dims();
    auto image = vtkSmartPointer<vtkImageData>::New();
    image->SetDimensions(static_cast<int>(d[0]), static_cast<int>(d[1]), static_cast<int>(d[2]));
    image->SetOrigin(o[0], o[1], o[2]);
    image->SetSpacing(s[0], s[1], s[2]);
    vtkNew<vtkFloatArray> a;
    a->SetName("f");
    a->SetNumberOfTuples(static_cast<vtkIdType>(d[0] * d[1] * d[2]));
    vtkIdType n = 0;
    for (size_t z = 0; z < d[2]; ++z)
        for (size_t y = 0; y < d[1]; ++y)
            for (size_t x = 0; x < d[0]; ++x)
                a->SetValue(n++, v.data[(x + lo[0]) + full[0] * ((y + lo[1]) + full[1] * (z + lo[2]))]);
    image->GetPointData()->SetScalars(a);
    return image;
}

struct SliceStats {
    size_t ambiguous = 0;  // squares with alternating corners
    size_t joined = 0;     // of those, where the decider joins the above corners
    size_t equal_iso = 0;  // samples equal to iso
};

SliceStats slice_stats(const tessera::Grid& g, int axis, size_t k, double iso) {
    SliceStats st;
    const auto d = g.dims();
    const auto fr = frame(axis);
    const size_t nu = d[fr[0]], nv = d[fr[1]];
    auto f = [&](size_t i, size_t j) { return static_cast<double>(slice_sample(g, axis, k, i, j)) - iso; };
    for (size_t j = 0; j < nv; ++j)
        for (size_t i = 0; i < nu; ++i) st.equal_iso += f(i, j) == 0.0;
    for (size_t j = 0; j + 1 < nv; ++j) {
        for (size_t i = 0; i + 1 < nu; ++i) {
            const double c[4] = {f(i, j), f(i + 1, j), f(i + 1, j + 1), f(i, j + 1)};
            const bool a[4] = {c[0] > 0, c[1] > 0, c[2] > 0, c[3] > 0};
            if (a[0] == a[2] && a[1] == a[3] && a[0] != a[1]) {
                ++st.ambiguous;
                // decider::above_joined: a, c above: a*c > b*d.
                const bool joined = a[0] ? c[0] * c[2] > c[1] * c[3] : c[1] * c[3] > c[0] * c[2];
                st.joined += joined;
            }
        }
    }
    return st;
}

struct Comparison {
    size_t t_points = 0, v_points = 0, t_segments = 0, v_segments = 0;
    size_t unmatched = 0;       // VTK points with no Tessera vertex within tolerance (or reused)
    double max_diff = 0.0;      // max |position difference| / bbox size
    size_t differing = 0;       // Tessera segments (unordered) absent from VTK
    size_t same_direction = 0;  // VTK segments with Tessera's direction
    size_t reversed = 0;        // VTK segments in the opposite direction
};

// Matches VTK's points to Tessera's (nearest within tol, one to one) and compares segments.
Comparison compare(const Lines& t, const Lines& v, double bbox) {
    Comparison c;
    c.t_points = t.points.size();
    c.v_points = v.points.size();
    c.t_segments = t.segments.size();
    c.v_segments = v.segments.size();
    const double tol = 1e-6 * bbox;
    std::vector<size_t> order(t.points.size());
    for (size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return t.points[a] < t.points[b]; });
    std::vector<size_t> map(v.points.size(), SIZE_MAX);
    std::vector<char> used(t.points.size(), 0);
    for (size_t i = 0; i < v.points.size(); ++i) {
        const P2 p = v.points[i];
        auto lo = std::lower_bound(order.begin(), order.end(), p[0] - tol,
                                   [&](size_t a, double x) { return t.points[a][0] < x; });
        double best = INFINITY;
        size_t best_id = SIZE_MAX;
        for (auto it = lo; it != order.end() && t.points[*it][0] <= p[0] + tol; ++it) {
            const P2 q = t.points[*it];
            const double dd = std::max(std::fabs(q[0] - p[0]), std::fabs(q[1] - p[1]));
            if (dd < best) {
                best = dd;
                best_id = *it;
            }
        }
        if (best_id == SIZE_MAX || best > tol || used[best_id]) {
            ++c.unmatched;
            continue;
        }
        used[best_id] = 1;
        map[i] = best_id;
        c.max_diff = std::max(c.max_diff, best / bbox);
    }
    std::set<Seg> tset;
    std::set<Seg> tdir(t.segments.begin(), t.segments.end());
    for (const Seg& s : t.segments) tset.insert(unordered(s.first, s.second));
    std::multiset<Seg> vset;
    for (const Seg& s : v.segments) {
        if (map[s.first] == SIZE_MAX || map[s.second] == SIZE_MAX) continue;
        const Seg m{map[s.first], map[s.second]};
        vset.insert(unordered(m.first, m.second));
        c.same_direction += tdir.count(m);
        c.reversed += tdir.count(Seg{m.second, m.first});
    }
    for (const Seg& s : tset) c.differing += vset.count(s) == 0;
    return c;
}

struct Totals {
    Comparison sum;
    SliceStats stats;
    double max_diff = 0.0;
};

// Compares every slice of g normal to `axis` with both VTK filters.
void run_field(const std::string& field, const tessera::Grid& g, double iso, int axis = 2) {
    const auto d = g.dims();
    const auto s = g.spacing();
    const auto fr = frame(axis);
    const double bbox = std::max(s[fr[0]] * static_cast<double>(d[fr[0]] - 1),
                                 s[fr[1]] * static_cast<double>(d[fr[1]] - 1));
    const std::string name = field + " axis " + "xyz"[axis];
    const tessera::PolygonStack stack = tessera::PolygonStack::slices(g, static_cast<uint32_t>(axis), iso);
    // vtkFlyingEdges2D (VTK 9.1) puts the points of an image normal to x or y
    // in the x-y plane (measured: a 1x3x3 image with origin (0.5, 0, 0) gives
    // points at (0.5 + y, z, 0)), so it is compared on z-slices only.
    const int filters = axis == 2 ? 2 : 1;
    for (int filter = 0; filter < filters; ++filter) {
        const char* fname = filter == 0 ? "vtkMarchingSquares" : "vtkFlyingEdges2D";
        Totals tot;
        size_t slices_off = 0;  // slices where the differences are not 2 per joined square
        for (size_t k = 0; k < d[axis]; ++k) {
            auto image = image_of_slice(g, axis, k);
            vtkSmartPointer<vtkPolyData> out;
            if (filter == 0) {
                vtkNew<vtkMarchingSquares> ms;
                ms->SetInputData(image);
                ms->SetValue(0, iso);
                ms->Update();
                out = ms->GetOutput();
            } else {
                vtkNew<vtkFlyingEdges2D> fe;
                fe->SetInputData(image);
                fe->SetValue(0, iso);
                fe->ComputeScalarsOff();
                fe->Update();
                out = fe->GetOutput();
            }
            const Comparison c = compare(tessera_lines(stack, k), vtk_lines(out, axis), bbox);
            const SliceStats st = slice_stats(g, axis, k, iso);
            slices_off += c.differing != 2 * st.joined;
            tot.sum.t_points += c.t_points;
            tot.sum.v_points += c.v_points;
            tot.sum.t_segments += c.t_segments;
            tot.sum.v_segments += c.v_segments;
            tot.sum.unmatched += c.unmatched;
            tot.sum.differing += c.differing;
            tot.sum.same_direction += c.same_direction;
            tot.sum.reversed += c.reversed;
            tot.max_diff = std::max(tot.max_diff, c.max_diff);
            tot.stats.ambiguous += st.ambiguous;
            tot.stats.joined += st.joined;
            tot.stats.equal_iso += st.equal_iso;
        }
        const Comparison& c = tot.sum;
        char buf[512];
        std::snprintf(buf, sizeof buf, "%zu vs %zu vertices, %zu unmatched, max difference %.3g of the bbox",
                      c.t_points, c.v_points, c.unmatched, tot.max_diff);
        report(c.t_points == c.v_points && c.unmatched == 0 && tot.max_diff <= 1e-6,
               name + " " + fname + ": vertices", buf);
        std::snprintf(buf, sizeof buf, "%zu vs %zu segments (%zu with Tessera's direction)", c.t_segments,
                      c.v_segments, c.same_direction);
        report(c.t_segments == c.v_segments, name + " " + fname + ": segment counts", buf);
        std::snprintf(buf, sizeof buf,
                      "%zu ambiguous squares (decider joins the above corners in %zu); %zu segments "
                      "differ = %zu squares connected differently",
                      tot.stats.ambiguous, tot.stats.joined, c.differing, c.differing / 2);
        report(c.differing == 2 * tot.stats.joined && slices_off == 0,
               name + " " + fname + ": connectivity differs exactly in the ambiguous squares the decider joins",
               buf);
        if (filter == 0) {
            // vtkMarchingSquares orients its segments consistently in VTK's
            // image frame: on x- and z-normal slices that is Tessera's frame,
            // on y-normal ones VTK's (x, z) is Tessera's (z, x) mirrored.
            const size_t shared = c.v_segments - c.differing;
            const size_t agree = axis == 1 ? c.reversed : c.same_direction;
            std::snprintf(buf, sizeof buf, "%zu shared segments: %zu same direction, %zu reversed", shared,
                          c.same_direction, c.reversed);
            report(agree == shared,
                   name + " " + fname + (axis == 1 ? ": every shared segment reversed (mirrored frame)"
                                                   : ": every shared segment has Tessera's direction"),
                   buf);
        }
        std::snprintf(buf, sizeof buf, "%zu samples equal to iso", tot.stats.equal_iso);
        report(tot.stats.equal_iso == 0, name + ": no sample equals iso", buf);
    }
}

tessera::Grid planar(size_t n, const std::function<double(double, double)>& f) {
    const double h = 2.0 / static_cast<double>(n - 1);
    std::vector<float> v(n * n);
    for (size_t j = 0; j < n; ++j)
        for (size_t i = 0; i < n; ++i)
            v[i + n * j] = static_cast<float>(f(-1.0 + static_cast<double>(i) * h, -1.0 + static_cast<double>(j) * h));
    return tessera::Grid::create<float>({n, n, 1}, {-1.0, -1.0, 0.0}, {h, h, 1.0}, v);
}

}  // namespace

int main() {
    try {
        run_field("circle", planar(101, [](double x, double y) { return 0.6 - std::hypot(x - 0.013, y + 0.021); }),
                  0.0);
        run_field("annulus",
                  planar(101,
                         [](double x, double y) {
                             const double r = std::hypot(x - 0.01, y + 0.02);
                             return std::min(r - 0.3, 0.7 - r);
                         }),
                  0.0);
        const tessera::Grid ml = tessera::Grid::marschner_lobb(41);
        for (int axis = 0; axis < 3; ++axis) run_field("marschner-lobb 41^3", ml, 0.5, axis);
    } catch (const tessera::Error& e) {
        std::printf("[FAIL] tessera::Error %s: %s\n", e.status_name(), e.what());
        return 1;
    }
    std::printf("%d checks, %d failures\n", checks, failures);
    return failures == 0 ? 0 : 1;
}
