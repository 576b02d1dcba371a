// Loop subdivision (tsr_subdivide_loop) against OpenSubdiv 3.5's
// Far::TopologyRefiner (SCHEME_LOOP) + Far::PrimvarRefinerReal<double> on
// the same meshes and tags, levels 1-4: the same vertex count and order,
// positions equal to 1e-12 of the bounding-box diagonal (both sides compute
// in double; only the order of summation differs), and the same triangles
// in the same order (hole faces left out of Tessera's output, skipped on
// OpenSubdiv's side). Then limit positions and both tangents, vertex by
// vertex in OpenSubdiv's scaling (tsr_subdiv_limit on a Loop refiner),
// against PrimvarRefinerReal<double>::Limit at levels 0-3, to 1e-12 of the
// diagonal; any vertex off by more is printed.
//
// Meshes: an icosahedron; an open triangle fan (both boundary rules); a
// tetrahedron with creases of sharpness 1, 2.5 and infinity, a semi-sharp
// 0.5 edge and a corner (uniform and Chaikin creasing); a triangulated
// 8x6 torus with a ring of creases (Chaikin); an icosahedron with a hole; a
// non-manifold mesh (a fin, two triangles along an edge the same way).
#include <tessera.h>

#include "compare_common.hpp"
#include "loop_meshes.hpp"
#include "osd_point.hpp"

#include <opensubdiv/far/primvarRefiner.h>
#include <opensubdiv/far/topologyDescriptor.h>
#include <opensubdiv/far/topologyRefinerFactory.h>
#include <opensubdiv/version.h>

#include <cmath>
#include <string>

using namespace OpenSubdiv;
using loop_meshes::Mesh;
using loop_meshes::plain;
using loop_meshes::Tri;

namespace {

Mesh creased_tetrahedron(bool chaikin) {
    Mesh m = plain(loop_meshes::tetrahedron(),
                   chaikin ? "creased tetrahedron, CREASE_CHAIKIN" : "creased tetrahedron");
    m.chaikin = chaikin;
    m.crease_pairs = {0, 1, 1, 2, 2, 3, 0, 3};
    m.crease_sharpness = {1.0f, 2.5f, 10.0f, 0.5f};
    m.corners = {1};
    m.corner_sharpness = {10.0f};
    return m;
}

Mesh crease_ring() {
    Mesh m = plain(loop_meshes::torus(), "triangulated torus with a crease ring, CREASE_CHAIKIN");
    m.chaikin = true;
    const float sharpness[8] = {0.5f, 1.5f, 3.0f, 2.2f, 0.8f, 4.0f, 1.2f, 2.7f};
    for (int i = 0; i < 8; ++i) {
        m.crease_pairs.insert(m.crease_pairs.end(), {i, (i + 1) % 8});
        m.crease_sharpness.push_back(sharpness[i]);
    }
    m.corners = {3};
    m.corner_sharpness = {1.7f};
    return m;
}

Mesh non_manifold() {
    Tri t;
    t.name = "non-manifold fin and same-way pair";
    for (int v = 0; v < 11; ++v)
        t.positions.insert(t.positions.end(),
                           {std::cos(0.9 * v) * (1.0 + 0.1 * v), std::sin(1.7 * v), 0.3 * v - 0.02 * v * v});
    t.add({0, 1, 2});
    t.add({1, 0, 3});
    t.add({0, 1, 4});
    t.add({5, 6, 7});
    t.add({5, 6, 8});
    t.add({6, 9, 7});
    t.add({10, 5, 7});
    return plain(t);
}

Far::TopologyRefiner* osd_refiner(const Mesh& m, int levels, bool full_topology) {
    const Tri& t = m.tri;
    static std::vector<int> counts;
    counts.assign(static_cast<size_t>(t.num_faces()), 3);
    Far::TopologyDescriptor desc;
    desc.numVertices = t.num_vertices();
    desc.numFaces = t.num_faces();
    desc.numVertsPerFace = counts.data();
    desc.vertIndicesPerFace = t.indices.data();
    desc.numCreases = static_cast<int>(m.crease_sharpness.size());
    desc.creaseVertexIndexPairs = m.crease_pairs.data();
    desc.creaseWeights = m.crease_sharpness.data();
    desc.numCorners = static_cast<int>(m.corners.size());
    desc.cornerVertexIndices = m.corners.data();
    desc.cornerWeights = m.corner_sharpness.data();
    desc.numHoles = static_cast<int>(m.holes.size());
    desc.holeIndices = m.holes.data();
    Sdc::Options o;
    o.SetVtxBoundaryInterpolation(m.edge_and_corner ? Sdc::Options::VTX_BOUNDARY_EDGE_AND_CORNER
                                                    : Sdc::Options::VTX_BOUNDARY_EDGE_ONLY);
    o.SetCreasingMethod(m.chaikin ? Sdc::Options::CREASE_CHAIKIN : Sdc::Options::CREASE_UNIFORM);
    using Factory = Far::TopologyRefinerFactory<Far::TopologyDescriptor>;
    Far::TopologyRefiner* r = Factory::Create(desc, Factory::Options(Sdc::SCHEME_LOOP, o));
    Far::TopologyRefiner::UniformOptions uo(levels);
    uo.fullTopologyInLastLevel = full_topology;
    r->RefineUniform(uo);
    return r;
}

// OpenSubdiv's positions at every level, level 0 first, in one buffer;
// returns the last level's first point.
Point* osd_interpolate(Far::TopologyRefiner* r, const Tri& t, std::vector<Point>& buf) {
    buf.assign(static_cast<size_t>(r->GetNumVerticesTotal()), Point{});
    for (int v = 0; v < t.num_vertices(); ++v)
        for (int d = 0; d < 3; ++d) buf[static_cast<size_t>(v)].p[d] = t.positions[static_cast<size_t>(3 * v + d)];
    Far::PrimvarRefinerReal<double> pr(*r);
    Point* src = buf.data();
    for (int l = 1; l <= r->GetMaxLevel(); ++l) {
        Point* dst = src + r->GetLevel(l - 1).GetNumVertices();
        pr.Interpolate(l, src, dst);
        src = dst;
    }
    return src;
}

struct CMesh {
    std::vector<size_t> offsets{0};
    std::vector<uint32_t> idx, pairs, corners, holes;
    tsr_subdiv_tags tags{};
    tsr_subdiv_options opts = tsr_subdiv_options_default();
};

void to_c(const Mesh& m, CMesh& c) {
    for (int f = 0; f < m.tri.num_faces(); ++f) c.offsets.push_back(c.offsets.back() + 3);
    c.idx.assign(m.tri.indices.begin(), m.tri.indices.end());
    c.pairs.assign(m.crease_pairs.begin(), m.crease_pairs.end());
    c.corners.assign(m.corners.begin(), m.corners.end());
    c.holes.assign(m.holes.begin(), m.holes.end());
    c.tags.n_creases = m.crease_sharpness.size();
    c.tags.crease_vertices = c.pairs.data();
    c.tags.crease_sharpness = m.crease_sharpness.data();
    c.tags.n_corners = c.corners.size();
    c.tags.corner_vertices = c.corners.data();
    c.tags.corner_sharpness = m.corner_sharpness.data();
    c.tags.n_holes = c.holes.size();
    c.tags.holes = c.holes.data();
    c.opts.boundary = m.edge_and_corner ? TSR_BOUNDARY_EDGE_AND_CORNER : TSR_BOUNDARY_EDGE_ONLY;
    c.opts.creasing = m.chaikin ? TSR_CREASING_CHAIKIN : TSR_CREASING_UNIFORM;
}

void compare(const Mesh& m, int levels) {
    const Tri& t = m.tri;
    Far::TopologyRefiner* r = osd_refiner(m, levels, false);
    std::vector<Point> buf;
    const Point* src = osd_interpolate(r, t, buf);
    const Far::TopologyLevel& last = r->GetLevel(levels);

    CMesh c;
    to_c(m, c);
    tsr_surface* s = nullptr;
    check_status(tsr_subdivide_loop(t.positions.data(), static_cast<size_t>(t.num_vertices()), c.offsets.data(),
                                    static_cast<size_t>(t.num_faces()), c.idx.data(), &c.tags, &c.opts,
                                    static_cast<uint32_t>(levels), &s),
                 "tsr_subdivide_loop");
    size_t n_vertices = 0, n_faces = 0, n_indices = 0;
    check_status(tsr_surface_counts(s, &n_vertices, &n_faces, &n_indices), "counts");
    const double* pos = nullptr;
    const size_t* foff = nullptr;
    const uint32_t* fidx = nullptr;
    check_status(tsr_surface_arrays(s, &pos, &foff, &fidx, nullptr), "arrays");

    const double diag = loop_meshes::diagonal(t.positions);
    const bool same_count = n_vertices == static_cast<size_t>(last.GetNumVertices());
    double worst = 0.0;
    if (same_count)
        for (size_t v = 0; v < n_vertices; ++v)
            for (int d = 0; d < 3; ++d) worst = std::max(worst, std::fabs(pos[3 * v + d] - src[v].p[d]));
    bool same_faces = true;
    size_t f_out = 0;
    for (int f = 0; f < last.GetNumFaces() && same_faces; ++f) {
        if (last.IsFaceHole(f)) continue;
        Far::ConstIndexArray fv = last.GetFaceVertices(f);
        if (f_out >= n_faces || foff[f_out + 1] - foff[f_out] != static_cast<size_t>(fv.size())) {
            same_faces = false;
            break;
        }
        for (int k = 0; k < fv.size(); ++k)
            if (fidx[foff[f_out] + static_cast<size_t>(k)] != static_cast<uint32_t>(fv[k])) same_faces = false;
        ++f_out;
    }
    same_faces = same_faces && f_out == n_faces;
    std::printf("%s, level %d: %zu vertices, %zu faces; max |difference| %.2e (%.2e of the diagonal)\n",
                m.label.c_str(), levels, n_vertices, n_faces, worst, worst / diag);
    expect(same_count, "same vertex count as OpenSubdiv");
    expect(same_count && worst <= 1e-12 * diag, "positions within 1e-12 of the bounding-box diagonal");
    expect(same_faces, "same faces in the same order (holes left out)");
    tsr_surface_free(s);
    delete r;
}

// Limit positions and tangents at the vertices of level `levels`.
void compare_limit(const Mesh& m, int levels) {
    const Tri& t = m.tri;
    Far::TopologyRefiner* r = osd_refiner(m, levels, true);
    std::vector<Point> buf;
    Point* src = osd_interpolate(r, t, buf);
    const size_t n = static_cast<size_t>(r->GetLevel(levels).GetNumVertices());
    std::vector<Point> lim(n), t1(n), t2(n);
    Point *lp = lim.data(), *t1p = t1.data(), *t2p = t2.data();
    Far::PrimvarRefinerReal<double> pr(*r);
    pr.Limit(src, lp, t1p, t2p);

    CMesh c;
    to_c(m, c);
    tsr_subdiv_refiner* refiner = nullptr;
    check_status(tsr_subdiv_refine_loop(static_cast<size_t>(t.num_vertices()), c.offsets.data(),
                                        static_cast<size_t>(t.num_faces()), c.idx.data(), &c.tags, &c.opts,
                                        static_cast<uint32_t>(levels), &refiner),
                 "tsr_subdiv_refine_loop");
    size_t nv = 0;
    check_status(tsr_subdiv_level_counts(refiner, static_cast<uint32_t>(levels), &nv, nullptr), "level counts");
    std::vector<double> p(3 * nv), u(3 * nv), w(3 * nv);
    check_status(tsr_subdiv_limit(refiner, static_cast<uint32_t>(levels), t.positions.data(), 3, p.data(),
                                  u.data(), w.data()),
                 "tsr_subdiv_limit");
    const double diag = loop_meshes::diagonal(t.positions);
    double worst = 0.0, worst_t1 = 0.0, worst_t2 = 0.0;
    const bool same_count = nv == n;
    if (same_count)
        for (size_t v = 0; v < n; ++v) {
            double d1 = 0.0, d2 = 0.0;
            for (int d = 0; d < 3; ++d) {
                worst = std::max(worst, std::fabs(p[3 * v + d] - lim[v].p[d]));
                d1 = std::max(d1, std::fabs(u[3 * v + d] - t1[v].p[d]));
                d2 = std::max(d2, std::fabs(w[3 * v + d] - t2[v].p[d]));
            }
            if (std::max(d1, d2) > 1e-12 * diag)
                std::printf("  vertex %zu: tangent 1 off by %.2e, tangent 2 by %.2e of the diagonal\n", v, d1 / diag,
                            d2 / diag);
            worst_t1 = std::max(worst_t1, d1);
            worst_t2 = std::max(worst_t2, d2);
        }
    std::printf("%s, limit at level %d: %zu vertices; positions %.2e, tangent 1 %.2e, tangent 2 %.2e of the diagonal\n",
                m.label.c_str(), levels, nv, worst / diag, worst_t1 / diag, worst_t2 / diag);
    expect(same_count, "same vertex count as OpenSubdiv");
    expect(same_count && worst <= 1e-12 * diag, "limit positions within 1e-12 of the bounding-box diagonal");
    expect(same_count && worst_t1 <= 1e-12 * diag && worst_t2 <= 1e-12 * diag,
           "limit tangents (OpenSubdiv's scaling) within 1e-12 of the bounding-box diagonal");
    tsr_subdiv_refiner_free(refiner);
    delete r;
}

}  // namespace

int main() {
    std::printf("OpenSubdiv %d.%d.%d\n", OPENSUBDIV_VERSION_MAJOR, OPENSUBDIV_VERSION_MINOR, OPENSUBDIV_VERSION_PATCH);
    Mesh corner_fan = plain(loop_meshes::fan(), "open fan, edge-and-corner");
    corner_fan.edge_and_corner = true;
    Mesh holed = plain(loop_meshes::icosahedron(), "icosahedron with a hole");
    holed.holes = {3};
    const Mesh meshes[] = {plain(loop_meshes::icosahedron()),
                           plain(loop_meshes::fan(), "open fan, edge-only"),
                           corner_fan,
                           creased_tetrahedron(false),
                           creased_tetrahedron(true),
                           plain(loop_meshes::torus()),
                           crease_ring(),
                           holed,
                           non_manifold()};
    for (const Mesh& m : meshes)
        for (int levels = 1; levels <= 4; ++levels) compare(m, levels);
    for (const Mesh& m : meshes)
        for (int levels = 0; levels <= 3; ++levels) compare_limit(m, levels);
    return failures ? 1 : 0;
}
