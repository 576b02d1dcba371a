// Probe: how Far (OpenSubdiv 3.5) refines faces that list a vertex twice.
// g++ -O1 degenerate.cpp -losdCPU -o degenerate && ./degenerate
#include <opensubdiv/far/topologyDescriptor.h>
#include <opensubdiv/far/primvarRefiner.h>
#include <cstdio>
#include <vector>
using namespace OpenSubdiv;
typedef Far::TopologyDescriptor Desc;
struct V { double p[3]; void Clear(void* =0){p[0]=p[1]=p[2]=0;} void AddWithWeight(V const&s,double w){for(int i=0;i<3;i++)p[i]+=w*s.p[i];} };
static const char* rule(Sdc::Crease::Rule r){ switch(r){case Sdc::Crease::RULE_SMOOTH:return "smooth";case Sdc::Crease::RULE_DART:return "dart";case Sdc::Crease::RULE_CREASE:return "crease";case Sdc::Crease::RULE_CORNER:return "corner";default:return "unknown";} }
static void run(const char* name, Sdc::SchemeType scheme, Sdc::Options::VtxBoundaryInterpolation b,
                std::vector<int> counts, std::vector<int> idx, std::vector<V> pos, int levels) {
  Desc d; d.numVertices=(int)pos.size(); d.numFaces=(int)counts.size(); d.numVertsPerFace=counts.data(); d.vertIndicesPerFace=idx.data();
  Sdc::Options o; o.SetVtxBoundaryInterpolation(b);
  Far::TopologyRefiner* r=Far::TopologyRefinerFactory<Desc>::Create(d, Far::TopologyRefinerFactory<Desc>::Options(scheme,o));
  printf("== %s (%s, boundary %d)\n", name, scheme==Sdc::SCHEME_LOOP?"loop":"catmark", (int)b);
  if(!r){ printf("  REJECTED\n"); return; }
  Far::TopologyRefiner::UniformOptions uo(levels); uo.fullTopologyInLastLevel=true; r->RefineUniform(uo);
  for(int l=0;l<=1;l++){ auto const& L=r->GetLevel(l);
    printf(" level %d: V=%d E=%d F=%d\n",l,L.GetNumVertices(),L.GetNumEdges(),L.GetNumFaces());
    printf("  edges:"); for(int e=0;e<L.GetNumEdges();e++){auto ev=L.GetEdgeVertices(e); printf(" e%d(%d,%d)%s%s",e,ev[0],ev[1],L.GetEdgeSharpness(e)>=10?"S":"",L.IsEdgeNonManifold(e)?"N":"");} printf("\n");
    printf("  edge faces:"); for(int e=0;e<L.GetNumEdges();e++){auto ef=L.GetEdgeFaces(e); printf(" e%d[",e); for(int i=0;i<ef.size();i++)printf("%s%d",i?" ":"",ef[i]); printf("]");} printf("\n");
    printf("  verts:"); for(int v=0;v<L.GetNumVertices();v++){ printf(" v%d:%s%s%s",v,rule(L.GetVertexRule(v)),L.GetVertexSharpness(v)>=10?"S":"",L.IsVertexNonManifold(v)?"N":"");} printf("\n");
    printf("  vert edges:"); for(int v=0;v<L.GetNumVertices();v++){auto ve=L.GetVertexEdges(v); printf(" v%d[",v); for(int i=0;i<ve.size();i++)printf("%s%d",i?" ":"",ve[i]); printf("]");} printf("\n");
    printf("  vert faces:"); for(int v=0;v<L.GetNumVertices();v++){auto vf=L.GetVertexFaces(v); auto vl=L.GetVertexFaceLocalIndices(v); printf(" v%d[",v); for(int i=0;i<vf.size();i++)printf("%s%d/%d",i?" ":"",vf[i],vl[i]); printf("]");} printf("\n");
    printf("  faces:"); for(int f=0;f<L.GetNumFaces();f++){auto fv=L.GetFaceVertices(f); auto fe=L.GetFaceEdges(f); printf(" f%d[",f); for(int i=0;i<fv.size();i++)printf("%s%d",i?" ":"",fv[i]); printf("|"); for(int i=0;i<fe.size();i++)printf("%s%d",i?" ":"",fe[i]); printf("]%s",L.IsFaceHole(f)?"H":"");} printf("\n");
  }
  std::vector<V> buf(r->GetNumVerticesTotal()); for(size_t i=0;i<pos.size();i++) buf[i]=pos[i];
  Far::PrimvarRefinerReal<double> pr(*r); V* src=&buf[0];
  for(int l=1;l<=levels;l++){ V* dst=src+r->GetLevel(l-1).GetNumVertices(); pr.Interpolate(l,src,dst); src=dst; }
  V* p1=&buf[pos.size()];
  printf("  level 1 points:"); for(int v=0;v<r->GetLevel(1).GetNumVertices();v++) printf(" %d(%.6g %.6g %.6g)",v,p1[v].p[0],p1[v].p[1],p1[v].p[2]); printf("\n");
  delete r;
}
int main(){
  auto B=Sdc::Options::VTX_BOUNDARY_EDGE_ONLY;
  // a single quad collapsed to a triangle
  std::vector<V> q={{{0,0,0}},{{1,0,0}},{{0,1,0}}};
  run("quad [0 1 2 2]", Sdc::SCHEME_CATMARK, B, {4}, {0,1,2,2}, q, 2);
  run("quad [0 1 2 2] none", Sdc::SCHEME_CATMARK, Sdc::Options::VTX_BOUNDARY_NONE, {4}, {0,1,2,2}, q, 1);
  // a square pyramid whose four sides are quads collapsed at the apex (4)
  std::vector<V> pyr={{{0,0,0}},{{1,0,0}},{{1,1,0}},{{0,1,0}},{{0.5,0.5,1}}};
  run("pyramid of quads [b b' t t]", Sdc::SCHEME_CATMARK, B, {4,4,4,4,4}, {0,1,4,4, 1,2,4,4, 2,3,4,4, 3,0,4,4, 3,2,1,0}, pyr, 2);
  // non-consecutive repeats
  std::vector<V> four={{{0,0,0}},{{1,0,0}},{{1,1,0}},{{0,1,0}}};
  run("quad [0 1 0 2]", Sdc::SCHEME_CATMARK, B, {4}, {0,1,0,2}, four, 1);
  std::vector<V> six={{{0,0,0}},{{1,0,0}},{{1,1,0}},{{-1,0,0}},{{-1,-1,0}}};
  run("hexagon [0 1 2 0 3 4]", Sdc::SCHEME_CATMARK, B, {6}, {0,1,2,0,3,4}, six, 1);
  run("quad [0 0 0 0] + quad", Sdc::SCHEME_CATMARK, B, {4,4}, {0,1,2,3, 2,2,2,2}, four, 1);
  run("wrap [3 0 1 3]", Sdc::SCHEME_CATMARK, B, {4}, {3,0,1,3}, four, 1);
  // loop: tetrahedron with a degenerate triangle glued on edge 0-1
  std::vector<V> tet={{{0,0,0}},{{1,0,0}},{{0,1,0}},{{0,0,1}}};
  run("loop [0 1 1]", Sdc::SCHEME_LOOP, B, {3}, {0,1,1}, tet, 1);
  run("loop [0 1 0]", Sdc::SCHEME_LOOP, B, {3}, {0,1,0}, tet, 1);
  run("loop tet + [0 3 3]", Sdc::SCHEME_LOOP, B, {3,3,3,3,3}, {0,2,1, 0,1,3, 1,2,3, 2,0,3, 0,3,3}, tet, 1);
  // a closed pillow: the hexagon lists its centre twice, two triangles fill
  // the gaps, and the centre's faces form one fan through it twice
  std::vector<V> pil={{{0,0,0.1}},{{1,0.2,0}},{{0.8,1.1,0.3}},{{-1,-0.1,-0.2}},{{-0.7,-1.2,0.25}}};
  run("pillow [0 1 2 0 3 4] [0 2 1] [0 4 3]", Sdc::SCHEME_CATMARK, B, {6,3,3}, {0,1,2,0,3,4, 0,2,1, 0,4,3}, pil, 1);
  // 2-gon
  run("2-gon", Sdc::SCHEME_CATMARK, B, {2,4}, {0,1, 0,1,2,3}, four, 1);
}
