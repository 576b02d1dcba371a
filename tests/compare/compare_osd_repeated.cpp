// Faces that list a vertex more than once (issue 22, item 6): Catmull-Clark
// (tsr_subdivide_catmark) and Loop (tsr_subdivide_loop) against OpenSubdiv
// 3.5's Far::TopologyRefiner + Far::PrimvarRefinerReal<double> on meshes
// with such faces, under VTX_BOUNDARY_EDGE_ONLY, EDGE_AND_CORNER and NONE,
// levels 1-3: the same vertex count and order, positions equal to 1e-12 of
// the bounding-box diagonal (both sides compute in double; only the order
// of summation differs), and the same faces in the same order (hole faces
// left out of Tessera's output, skipped on OpenSubdiv's side).
//
// Meshes (made here, in the spirit of OpenSubdiv's catmark_nonman_quadpole
// and catmark_nonman_edges shapes): balls capped by a pole of 8 and of 64
// quads collapsed into triangles (f b b' t t), the first also with
// semi-sharp creases (Chaikin) and a tag on the pole's pair (t, t); an open grid with quads collapsed
// at a corner, across a wrap-around (f d a b d) and into a single vertex
// (f v v v v); quads that step back along an edge (f a b a c); a closed
// "pillow" whose hexagon lists its centre twice yet is a manifold fan
// there; for Loop, a tetrahedron with the triangle 0 3 3 on one edge, an
// open fan ending in a collapsed triangle (f c r r), and an octahedron with
// a triangle that goes there and back (f a b a) and one of a single vertex.
#include <tessera.h>

#include "compare_common.hpp"
#include "osd_point.hpp"
#include "quad_meshes.hpp"

#include <opensubdiv/far/primvarRefiner.h>
#include <opensubdiv/far/topologyDescriptor.h>
#include <opensubdiv/far/topologyRefinerFactory.h>
#include <opensubdiv/version.h>

#include <cmath>
#include <string>

using namespace OpenSubdiv;
using quad_meshes::add_face;
using quad_meshes::Mesh;

namespace {

double worst_of_all = 0.0;

void vertex(Mesh& m, double x, double y, double z) { m.positions.insert(m.positions.end(), {x, y, z}); }

// A ball: a ring of 8 vertices around a pole whose quads collapse into
// triangles at the top vertex, a second ring below, and an octagon.
Mesh quad_pole(int n) {
    Mesh m;
    m.name = "pole of " + std::to_string(n) + " collapsed quads";
    for (int k = 0; k < 2; ++k)
        for (int i = 0; i < n; ++i) {
            const double a = 6.283185307 * i / n + 0.1 * k, r = 1.0 + 0.07 * ((i * 5) % 3);
            vertex(m, r * std::cos(a), r * std::sin(a), k ? -0.6 : 0.2 + 0.03 * (i % 8));
        }
    vertex(m, 0.05, -0.02, 1.1);  // the pole, 2n
    for (int i = 0; i < n; ++i) add_face(m, {i, (i + 1) % n, 2 * n, 2 * n});
    for (int i = 0; i < n; ++i) add_face(m, {n + i, n + (i + 1) % n, (i + 1) % n, i});
    m.counts.push_back(n);
    for (int i = 2 * n - 1; i >= n; --i) m.indices.push_back(i);
    return m;
}

// The pole of 8 with semi-sharp creases up a side (2.5, and 1.5 along the
// ring) under Chaikin creasing, and an infinitely sharp tag on the pair
// (16, 16), which goes to the pole's first degenerate edge.
Mesh creased_pole() {
    Mesh m = quad_pole(8);
    m.name = "pole of 8 with creases, CREASE_CHAIKIN";
    m.chaikin = true;
    m.crease_pairs = {0, 16, 0, 1, 1, 2, 16, 16};
    m.crease_sharpness = {2.5f, 1.5f, 0.7f, 10.0f};
    return m;
}

// A 4x4 grid of quads with three of them collapsed: f 5 6 11 11 (a corner
// doubled), f 15 10 11 15 (a wrap-around repeat) and f 18 18 18 18 (one
// vertex).
Mesh collapsed_grid() {
    Mesh m;
    m.name = "grid with collapsed quads";
    for (int j = 0; j < 5; ++j)
        for (int i = 0; i < 5; ++i) vertex(m, i + 0.1 * j, j, 0.15 * ((i * 3 + j * 7) % 5));
    for (int j = 0; j < 4; ++j)
        for (int i = 0; i < 4; ++i) {
            const int v = i + 5 * j;
            if (v == 5)
                add_face(m, {5, 6, 11, 11});
            else if (v == 10)
                add_face(m, {15, 10, 11, 15});
            else if (v == 18)
                add_face(m, {18, 18, 18, 18});
            else
                add_face(m, {v, v + 1, v + 6, v + 5});
        }
    return m;
}

// A strip of quads with two that step back along an edge (f a b a c).
Mesh back_and_forth() {
    Mesh m;
    m.name = "quads stepping back along an edge";
    for (int j = 0; j < 2; ++j)
        for (int i = 0; i < 4; ++i) vertex(m, i, j, 0.2 * ((i + 2 * j) % 3));
    vertex(m, 1.5, 2.0, 0.4);
    vertex(m, 2.5, -1.0, -0.3);
    for (int i = 0; i < 3; ++i) add_face(m, {i, i + 1, i + 5, i + 4});
    add_face(m, {5, 6, 5, 8});
    add_face(m, {2, 1, 2, 9});
    return m;
}

// A closed pillow: a hexagon listing its centre 0 twice (f 0 1 2 0 3 4)
// and two triangles filling the gaps, so that vertex 0's faces form one
// fan through it twice (OpenSubdiv finds 0 manifold, and smooth).
Mesh pillow() {
    Mesh m;
    m.name = "pillow: a hexagon through its centre twice";
    vertex(m, 0.0, 0.0, 0.1);
    vertex(m, 1.0, 0.2, 0.0);
    vertex(m, 0.8, 1.1, 0.3);
    vertex(m, -1.0, -0.1, -0.2);
    vertex(m, -0.7, -1.2, 0.25);
    add_face(m, {0, 1, 2, 0, 3, 4});
    add_face(m, {0, 2, 1});
    add_face(m, {0, 4, 3});
    return m;
}

Mesh tetrahedron_with_degenerate_triangle() {
    Mesh m;
    m.name = "Loop: tetrahedron with f 0 3 3";
    vertex(m, 0.0, 0.0, 0.0);
    vertex(m, 1.0, 0.1, 0.0);
    vertex(m, 0.2, 1.0, -0.1);
    vertex(m, 0.1, 0.3, 1.0);
    add_face(m, {0, 2, 1});
    add_face(m, {0, 1, 3});
    add_face(m, {1, 2, 3});
    add_face(m, {2, 0, 3});
    add_face(m, {0, 3, 3});
    return m;
}

Mesh fan_with_collapsed_triangle() {
    Mesh m;
    m.name = "Loop: open fan ending in f c r r";
    vertex(m, 0.0, 0.0, 0.3);
    for (int i = 0; i < 6; ++i) vertex(m, std::cos(0.9 * i), std::sin(0.9 * i), 0.1 * (i % 3));
    for (int i = 1; i < 6; ++i) add_face(m, {0, i, i + 1});
    add_face(m, {0, 6, 6});
    return m;
}

Mesh octahedron_with_degenerate_triangles() {
    Mesh m;
    m.name = "Loop: octahedron with f a b a and f v v v";
    vertex(m, 1.0, 0.0, 0.0);
    vertex(m, -1.0, 0.1, 0.0);
    vertex(m, 0.0, 1.0, 0.1);
    vertex(m, 0.1, -1.0, 0.0);
    vertex(m, 0.0, 0.0, 1.2);
    vertex(m, 0.0, 0.1, -1.0);
    const int t[8][3] = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4}, {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
    for (const auto& f : t) add_face(m, {f[0], f[1], f[2]});
    add_face(m, {4, 0, 4});
    add_face(m, {5, 5, 5});
    return m;
}

enum class Boundary { EdgeOnly, EdgeAndCorner, None };

const char* boundary_name(Boundary b) {
    return b == Boundary::EdgeOnly ? "edge-only" : b == Boundary::EdgeAndCorner ? "edge-and-corner" : "none";
}

void compare(const Mesh& m, bool loop, Boundary boundary, int levels) {
    const int nv = static_cast<int>(m.positions.size() / 3);
    Far::TopologyDescriptor desc;
    desc.numVertices = nv;
    desc.numFaces = static_cast<int>(m.counts.size());
    desc.numVertsPerFace = m.counts.data();
    desc.vertIndicesPerFace = m.indices.data();
    desc.numCreases = static_cast<int>(m.crease_sharpness.size());
    desc.creaseVertexIndexPairs = m.crease_pairs.data();
    desc.creaseWeights = m.crease_sharpness.data();
    Sdc::Options o;
    o.SetCreasingMethod(m.chaikin ? Sdc::Options::CREASE_CHAIKIN : Sdc::Options::CREASE_UNIFORM);
    o.SetVtxBoundaryInterpolation(boundary == Boundary::None            ? Sdc::Options::VTX_BOUNDARY_NONE
                                  : boundary == Boundary::EdgeAndCorner ? Sdc::Options::VTX_BOUNDARY_EDGE_AND_CORNER
                                                                        : Sdc::Options::VTX_BOUNDARY_EDGE_ONLY);
    using Factory = Far::TopologyRefinerFactory<Far::TopologyDescriptor>;
    Far::TopologyRefiner* r =
        Factory::Create(desc, Factory::Options(loop ? Sdc::SCHEME_LOOP : Sdc::SCHEME_CATMARK, o));
    if (!r) {
        std::fprintf(stderr, "%s: OpenSubdiv rejects the mesh\n", m.name.c_str());
        std::exit(1);
    }
    r->RefineUniform(Far::TopologyRefiner::UniformOptions(levels));
    std::vector<Point> buf(static_cast<size_t>(r->GetNumVerticesTotal()));
    for (int v = 0; v < nv; ++v)
        for (int d = 0; d < 3; ++d) buf[v].p[d] = m.positions[3 * v + d];
    Far::PrimvarRefinerReal<double> pr(*r);
    Point* src = buf.data();
    for (int l = 1; l <= levels; ++l) {
        Point* dst = src + r->GetLevel(l - 1).GetNumVertices();
        pr.Interpolate(l, src, dst);
        src = dst;
    }
    const Far::TopologyLevel& last = r->GetLevel(levels);

    std::vector<size_t> offsets{0};
    for (int c : m.counts) offsets.push_back(offsets.back() + static_cast<size_t>(c));
    std::vector<uint32_t> idx(m.indices.begin(), m.indices.end());
    std::vector<uint32_t> pairs(m.crease_pairs.begin(), m.crease_pairs.end());
    tsr_subdiv_tags tags{};
    tags.n_creases = m.crease_sharpness.size();
    tags.crease_vertices = pairs.data();
    tags.crease_sharpness = m.crease_sharpness.data();
    tsr_subdiv_options opts = tsr_subdiv_options_default();
    opts.creasing = m.chaikin ? TSR_CREASING_CHAIKIN : TSR_CREASING_UNIFORM;
    opts.boundary = boundary == Boundary::None            ? TSR_BOUNDARY_NONE
                    : boundary == Boundary::EdgeAndCorner ? TSR_BOUNDARY_EDGE_AND_CORNER
                                                          : TSR_BOUNDARY_EDGE_ONLY;
    tsr_surface* s = nullptr;
    if (loop)
        check_status(tsr_subdivide_loop(m.positions.data(), static_cast<size_t>(nv), offsets.data(), m.counts.size(),
                                        idx.data(), &tags, &opts, static_cast<uint32_t>(levels), &s),
                     "tsr_subdivide_loop");
    else
        check_status(tsr_subdivide_catmark(m.positions.data(), static_cast<size_t>(nv), offsets.data(),
                                           m.counts.size(), idx.data(), &tags, &opts, static_cast<uint32_t>(levels),
                                           &s),
                     "tsr_subdivide_catmark");
    size_t n_vertices = 0, n_faces = 0, n_indices = 0;
    check_status(tsr_surface_counts(s, &n_vertices, &n_faces, &n_indices), "counts");
    const double* pos = nullptr;
    const size_t* foff = nullptr;
    const uint32_t* fidx = nullptr;
    check_status(tsr_surface_arrays(s, &pos, &foff, &fidx, nullptr), "arrays");

    double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
    for (int v = 0; v < nv; ++v)
        for (int d = 0; d < 3; ++d) {
            lo[d] = std::min(lo[d], m.positions[3 * v + d]);
            hi[d] = std::max(hi[d], m.positions[3 * v + d]);
        }
    const double diag = std::sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) +
                                  (hi[2] - lo[2]) * (hi[2] - lo[2]));
    const bool same_count = n_vertices == static_cast<size_t>(last.GetNumVertices());
    double worst = 0.0;
    int printed = 0;
    if (same_count)
        for (size_t v = 0; v < n_vertices; ++v) {
            double off = 0.0;
            for (int d = 0; d < 3; ++d) off = std::max(off, std::fabs(pos[3 * v + d] - src[v].p[d]));
            worst = std::max(worst, off);
            if (off > 1e-12 * diag && printed++ < 5)
                std::printf("    vertex %zu: Tessera (%.17g %.17g %.17g), OpenSubdiv (%.17g %.17g %.17g)\n", v,
                            pos[3 * v], pos[3 * v + 1], pos[3 * v + 2], src[v].p[0], src[v].p[1], src[v].p[2]);
        }
    bool same_faces = true;
    size_t f_out = 0, holes = 0;
    for (int f = 0; f < last.GetNumFaces() && same_faces; ++f) {
        if (last.IsFaceHole(f)) {
            ++holes;
            continue;
        }
        Far::ConstIndexArray fv = last.GetFaceVertices(f);
        if (f_out >= n_faces || foff[f_out + 1] - foff[f_out] != static_cast<size_t>(fv.size())) {
            same_faces = false;
            break;
        }
        for (int c = 0; c < fv.size(); ++c)
            if (fidx[foff[f_out] + static_cast<size_t>(c)] != static_cast<uint32_t>(fv[c])) same_faces = false;
        ++f_out;
    }
    same_faces = same_faces && f_out == n_faces;
    worst_of_all = std::max(worst_of_all, worst / diag);
    std::printf("%s, boundary %s, level %d: %zu vertices, %zu faces (%zu holes); max |difference| %.2e (%.2e of "
                "the diagonal)\n",
                m.name.c_str(), boundary_name(boundary), levels, n_vertices, n_faces, holes, worst, worst / diag);
    expect(same_count, "same vertex count as OpenSubdiv");
    expect(same_count && worst <= 1e-12 * diag, "positions within 1e-12 of the bounding-box diagonal");
    expect(same_faces, "same faces in the same order (holes left out)");
    tsr_surface_free(s);
    delete r;
}

}  // namespace

int main() {
    std::printf("OpenSubdiv %d.%d.%d\n", OPENSUBDIV_VERSION_MAJOR, OPENSUBDIV_VERSION_MINOR, OPENSUBDIV_VERSION_PATCH);
    const Mesh quads[] = {quad_pole(8), quad_pole(64), creased_pole(), collapsed_grid(), back_and_forth(), pillow()};
    const Mesh triangles[] = {tetrahedron_with_degenerate_triangle(), fan_with_collapsed_triangle(),
                              octahedron_with_degenerate_triangles()};
    for (Boundary b : {Boundary::EdgeOnly, Boundary::EdgeAndCorner, Boundary::None})
        for (int levels = 1; levels <= 3; ++levels) {
            for (const Mesh& m : quads) compare(m, false, b, levels);
            for (const Mesh& m : triangles) compare(m, true, b, levels);
        }
    std::printf("largest difference over all cases: %.2e of the diagonal\n", worst_of_all);
    return failures ? 1 : 0;
}
