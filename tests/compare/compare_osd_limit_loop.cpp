// Loop limit evaluation (tsr_subdiv_evaluator_create_loop + tsr_subdiv_evaluate)
// against OpenSubdiv 3.5's Far::PatchTable for SCHEME_LOOP: adaptive
// refinement to isolation level 10, Gregory-triangle end caps
// (ENDCAP_GREGORY_BASIS), infinitely sharp patches, double precision through
// the local point stencil table, PatchMap::FindPatch + EvaluateBasis.
//
// Both sides use one ptex face per triangle, u, v >= 0, u + v <= 1, (0, 0)
// at vertex 0, (1, 0) at vertex 1, (0, 1) at vertex 2. EvaluateBasis
// returns derivatives along the base triangle's (u, v): it scales the
// sub-patch's by 2^depth and negates them on the rotated middle children,
// so Tessera's du and dv are compared unscaled.
//
// Sample points on every triangle: a grid (u, v) = (i, j)/8, i + j <= 8
// (corners, edges, interior), interior points off the grid, and points
// within 1e-3 of the corners. Points on LOOP patches above the isolation
// level (exact box-spline pieces of the limit surface): value within 1e-12
// and du, dv within 1e-10 of the bounding-box diagonal. Points on
// GREGORY_TRIANGLE end caps and on LOOP patches at the isolation level
// (which stand in for the limit next to extraordinary vertices, corners and
// crease ends): maximum differences printed, value within 1e-3 of the
// diagonal (derivatives only printed: at an irregular vertex itself
// Tessera's du, dv are a tangent-plane convention, docs/subdiv-limit.md §4).
//
// Meshes (tests/compare/loop_meshes.hpp): a triangulated 8x6 torus (all
// valence 6), an icosahedron (all valence 5), an open fan under both
// boundary rules, a tetrahedron with creases of sharpness 1, 2.5, infinity
// and 0.5 and a sharp corner, the torus with a ring of semi-sharp creases
// (Chaikin), and the same ring with uniform creasing. Skipped (exit 77
// through skip_missing) without OpenSubdiv.
#include <tessera.h>

#include "compare_common.hpp"
#include "loop_meshes.hpp"
#include "osd_point.hpp"

#include <opensubdiv/far/patchMap.h>
#include <opensubdiv/far/patchTableFactory.h>
#include <opensubdiv/far/primvarRefiner.h>
#include <opensubdiv/far/stencilTable.h>
#include <opensubdiv/far/topologyDescriptor.h>
#include <opensubdiv/far/topologyRefinerFactory.h>

#include <cmath>
#include <string>
#include <utility>

using namespace OpenSubdiv;
using loop_meshes::Mesh;
using loop_meshes::plain;
using loop_meshes::Tri;

namespace {

constexpr int kIsolation = 10;

Mesh fan(bool edge_and_corner) {
    Mesh m = plain(loop_meshes::fan(), edge_and_corner ? "open fan, edge-and-corner" : "open fan, edge-only");
    m.edge_and_corner = edge_and_corner;
    return m;
}

Mesh creased_tetrahedron() {
    Mesh m = plain(loop_meshes::tetrahedron(), "creased tetrahedron");
    m.crease_pairs = {0, 1, 1, 2, 2, 3, 0, 3};
    m.crease_sharpness = {1.0f, 2.5f, 10.0f, 0.5f};
    m.corners = {1};
    m.corner_sharpness = {10.0f};
    return m;
}

Mesh crease_ring(bool chaikin) {
    Mesh m = plain(loop_meshes::torus(), chaikin ? "triangulated torus with a crease ring, CREASE_CHAIKIN"
                                                 : "triangulated torus with a crease ring");
    m.chaikin = chaikin;
    const float sharpness[8] = {0.5f, 1.5f, 3.0f, 2.2f, 0.8f, 4.0f, 1.2f, 2.7f};
    for (int i = 0; i < 8; ++i) {
        m.crease_pairs.insert(m.crease_pairs.end(), {i, (i + 1) % 8});
        m.crease_sharpness.push_back(sharpness[i]);
    }
    return m;
}

Far::TopologyRefiner* osd_refiner(const Mesh& m, std::vector<int>& counts) {
    const Tri& t = m.tri;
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
    Sdc::Options o;
    o.SetVtxBoundaryInterpolation(m.edge_and_corner ? Sdc::Options::VTX_BOUNDARY_EDGE_AND_CORNER
                                                    : Sdc::Options::VTX_BOUNDARY_EDGE_ONLY);
    o.SetCreasingMethod(m.chaikin ? Sdc::Options::CREASE_CHAIKIN : Sdc::Options::CREASE_UNIFORM);
    using Factory = Far::TopologyRefinerFactory<Far::TopologyDescriptor>;
    return Factory::Create(desc, Factory::Options(Sdc::SCHEME_LOOP, o));
}

tsr_subdiv_evaluator* tessera_evaluator(const Mesh& m, size_t* n_ptex) {
    const Tri& t = m.tri;
    std::vector<size_t> offsets;
    for (int f = 0; f <= t.num_faces(); ++f) offsets.push_back(3 * static_cast<size_t>(f));
    std::vector<uint32_t> idx(t.indices.begin(), t.indices.end()), pairs(m.crease_pairs.begin(), m.crease_pairs.end()),
        corners(m.corners.begin(), m.corners.end());
    tsr_subdiv_tags tags{};
    tags.n_creases = m.crease_sharpness.size();
    tags.crease_vertices = pairs.data();
    tags.crease_sharpness = m.crease_sharpness.data();
    tags.n_corners = corners.size();
    tags.corner_vertices = corners.data();
    tags.corner_sharpness = m.corner_sharpness.data();
    tsr_subdiv_options opts = tsr_subdiv_options_default();
    opts.boundary = m.edge_and_corner ? TSR_BOUNDARY_EDGE_AND_CORNER : TSR_BOUNDARY_EDGE_ONLY;
    opts.creasing = m.chaikin ? TSR_CREASING_CHAIKIN : TSR_CREASING_UNIFORM;
    tsr_subdiv_evaluator* ev = nullptr;
    check_status(tsr_subdiv_evaluator_create_loop(static_cast<size_t>(t.num_vertices()), offsets.data(),
                                                  static_cast<size_t>(t.num_faces()), idx.data(), &tags, &opts,
                                                  t.positions.data(), 3, &ev, n_ptex),
                 "tsr_subdiv_evaluator_create_loop");
    return ev;
}

// (u, v) samples on a triangle: the grid (i, j)/8 with i + j <= 8, interior
// points off the grid, and points within 1e-3 of each corner.
std::vector<std::pair<double, double>> samples() {
    std::vector<std::pair<double, double>> s;
    const int n = 8;
    for (int i = 0; i <= n; ++i)
        for (int j = 0; i + j <= n; ++j) s.emplace_back(static_cast<double>(i) / n, static_cast<double>(j) / n);
    for (int i = 0; i < 6; ++i)
        for (int j = 0; i + j < 6; ++j) s.emplace_back((i + 0.3) / 6.5, (j + 0.2) / 6.5);
    for (double a : {3e-4, 9e-4})
        for (double b : {1e-4, 7e-4}) {
            s.emplace_back(a, b);
            s.emplace_back(1.0 - a - b, b);
            s.emplace_back(b, 1.0 - a - b);
        }
    return s;
}

struct Maxima {
    size_t n = 0;
    double value = 0.0, deriv = 0.0;
    void add(double e, double ed) {
        ++n;
        value = std::max(value, e);
        deriv = std::max(deriv, ed);
    }
};

void compare(const Mesh& m) {
    const Tri& t = m.tri;
    std::vector<int> counts;
    Far::TopologyRefiner* r = osd_refiner(m, counts);
    Far::PatchTableFactory::Options po(kIsolation);
    po.SetPatchPrecision<double>();
    po.SetEndCapType(Far::PatchTableFactory::Options::ENDCAP_GREGORY_BASIS);
    po.useInfSharpPatch = true;
    r->RefineAdaptive(po.GetRefineAdaptiveOptions());
    Far::PatchTable const* pt = Far::PatchTableFactory::Create(*r, po);
    const int n_ref = r->GetNumVerticesTotal(), n_loc = pt->GetNumLocalPoints();
    std::vector<Point> pv(static_cast<size_t>(n_ref + n_loc));
    for (int v = 0; v < t.num_vertices(); ++v)
        for (int d = 0; d < 3; ++d) pv[static_cast<size_t>(v)].p[d] = t.positions[static_cast<size_t>(3 * v + d)];
    Far::PrimvarRefinerReal<double> pr(*r);
    Point* src = pv.data();
    for (int l = 1; l <= r->GetMaxLevel(); ++l) {
        Point* dst = src + r->GetLevel(l - 1).GetNumVertices();
        pr.Interpolate(l, src, dst);
        src = dst;
    }
    if (n_loc) pt->GetLocalPointStencilTable<double>()->UpdateValues(pv.data(), pv.data() + n_ref);
    Far::PatchMap pmap(*pt);

    size_t n_ptex = 0;
    tsr_subdiv_evaluator* ev = tessera_evaluator(m, &n_ptex);
    expect(n_ptex == static_cast<size_t>(t.num_faces()), "one ptex face per triangle");

    std::vector<uint32_t> faces;
    std::vector<double> uv;
    std::vector<Point> ref, ref_du, ref_dv;
    std::vector<int> kind;  // 0: LOOP above the isolation level, 1: end cap or at the isolation level
    size_t n_missing = 0;
    for (int f = 0; f < t.num_faces(); ++f)
        for (const auto& [u, v] : samples()) {
            const Far::PatchTable::PatchHandle* h = pmap.FindPatch(f, u, v);
            if (!h) {
                ++n_missing;
                continue;
            }
            double w[20], wu[20], wv[20];
            pt->EvaluateBasis<double>(*h, u, v, w, wu, wv);
            Far::ConstIndexArray cvs = pt->GetPatchVertices(*h);
            Point P, Du, Dv;
            P.Clear();
            Du.Clear();
            Dv.Clear();
            for (int k = 0; k < cvs.size(); ++k) {
                P.AddWithWeight(pv[static_cast<size_t>(cvs[k])], w[k]);
                Du.AddWithWeight(pv[static_cast<size_t>(cvs[k])], wu[k]);
                Dv.AddWithWeight(pv[static_cast<size_t>(cvs[k])], wv[k]);
            }
            faces.push_back(static_cast<uint32_t>(f));
            uv.push_back(u);
            uv.push_back(v);
            ref.push_back(P);
            ref_du.push_back(Du);
            ref_dv.push_back(Dv);
            const bool loop = pt->GetPatchDescriptor(*h).GetType() == Far::PatchDescriptor::LOOP;
            kind.push_back(loop && pt->GetPatchParam(*h).GetDepth() < kIsolation ? 0 : 1);
        }
    expect(n_missing == 0, "OpenSubdiv has a patch at every sample");
    std::vector<double> val(3 * faces.size()), du(3 * faces.size()), dv(3 * faces.size());
    check_status(tsr_subdiv_evaluate(ev, faces.size(), faces.data(), uv.data(), val.data(), du.data(), dv.data()),
                 "tsr_subdiv_evaluate");
    Maxima reg, cap;
    for (size_t i = 0; i < faces.size(); ++i) {
        double e = 0.0, ed = 0.0;
        for (int d = 0; d < 3; ++d) {
            e = std::max(e, std::fabs(val[3 * i + d] - ref[i].p[d]));
            ed = std::max(ed, std::max(std::fabs(du[3 * i + d] - ref_du[i].p[d]),
                                       std::fabs(dv[3 * i + d] - ref_dv[i].p[d])));
        }
        (kind[i] == 0 ? reg : cap).add(e, ed);
    }
    const double diag = loop_meshes::diagonal(t.positions);
    std::printf("%s: %zu points; %zu on LOOP patches: value %.2e, derivatives %.2e; %zu on end caps / isolation "
                "level: value %.2e, derivatives %.2e (of the diagonal)\n",
                m.label.c_str(), faces.size(), reg.n, reg.value / diag, reg.deriv / diag, cap.n, cap.value / diag,
                cap.deriv / diag);
    expect(reg.value <= 1e-12 * diag, "LOOP patches: values within 1e-12 of the diagonal");
    expect(reg.deriv <= 1e-10 * diag, "LOOP patches: du, dv within 1e-10 of the diagonal");
    expect(cap.value <= 1e-3 * diag, "end caps: values within 1e-3 of the diagonal");
    tsr_subdiv_evaluator_free(ev);
    delete pt;
    delete r;
}

}  // namespace

int main() {
    const Mesh meshes[] = {plain(loop_meshes::torus()), plain(loop_meshes::icosahedron()), fan(false), fan(true),
                           creased_tetrahedron(), crease_ring(false), crease_ring(true)};
    for (const Mesh& m : meshes) compare(m);
    return failures ? 1 : 0;
}
