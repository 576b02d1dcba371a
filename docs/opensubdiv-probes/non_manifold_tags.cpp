#include <opensubdiv/far/topologyDescriptor.h>
#include <opensubdiv/far/primvarRefiner.h>
#include <cstdio>
#include <vector>
using namespace OpenSubdiv;
typedef Far::TopologyDescriptor Desc;
struct V { double p[3]; void Clear(void* =0){p[0]=p[1]=p[2]=0;} void AddWithWeight(V const&s,double w){for(int i=0;i<3;i++)p[i]+=w*s.p[i];} };
void info(const char* name, int nvtx, int nf, int* nv, int* vi){
  Desc d; d.numVertices=nvtx; d.numFaces=nf; d.numVertsPerFace=nv; d.vertIndicesPerFace=vi;
  Sdc::Options o; o.SetVtxBoundaryInterpolation(Sdc::Options::VTX_BOUNDARY_EDGE_ONLY);
  auto* r=Far::TopologyRefinerFactory<Desc>::Create(d, Far::TopologyRefinerFactory<Desc>::Options(Sdc::SCHEME_CATMARK,o));
  if(!r){printf("%s: create failed\n",name);return;}
  auto const& L=r->GetLevel(0); printf("%s:\n",name);
  for(int e=0;e<L.GetNumEdges();e++){auto ev=L.GetEdgeVertices(e); printf(" e%d(%d,%d) nf=%d sharp=%g nm=%d\n",e,ev[0],ev[1],L.GetEdgeFaces(e).size(),L.GetEdgeSharpness(e),(int)L.IsEdgeNonManifold(e));}
  for(int v=0;v<nvtx;v++) printf(" v%d rule=%d sharp=%g nm=%d\n",v,(int)L.GetVertexRule(v),L.GetVertexSharpness(v),(int)L.IsVertexNonManifold(v));
  delete r;
}
int main(){ setvbuf(stdout,0,_IONBF,0);
  { int nv[]={4,4}; int vi[]={0,1,2,3, 1,2,5,4}; info("opposite orientation (edge 1-2 same direction in both)",6,2,nv,vi);}
  { int nv[]={4,4,4}; int vi[]={0,1,2,3, 1,0,4,5, 0,1,6,7}; info("3 faces on edge 0-1",8,3,nv,vi);}
  // limit with minimal topology
  { double cv[8][3]={{-.5,-.5,.5},{.5,-.5,.5},{-.5,.5,.5},{.5,.5,.5},{-.5,.5,-.5},{.5,.5,-.5},{-.5,-.5,-.5},{.5,-.5,-.5}};
    int nv[6]={4,4,4,4,4,4}; int vi[24]={0,1,3,2, 2,3,5,4, 4,5,7,6, 6,7,1,0, 1,7,5,3, 6,0,2,4};
    Desc d; d.numVertices=8; d.numFaces=6; d.numVertsPerFace=nv; d.vertIndicesPerFace=vi;
    auto* r=Far::TopologyRefinerFactory<Desc>::Create(d, Far::TopologyRefinerFactory<Desc>::Options(Sdc::SCHEME_CATMARK,Sdc::Options()));
    r->RefineUniform(Far::TopologyRefiner::UniformOptions(1));
    std::vector<V> verts(r->GetNumVerticesTotal()); for(int i=0;i<8;i++) for(int k=0;k<3;k++) verts[i].p[k]=cv[i][k];
    Far::PrimvarRefinerReal<double> pr(*r); V* s0=&verts[0]; V* d0=&verts[8]; pr.Interpolate(1,s0,d0);
    std::vector<V> lim(r->GetLevel(1).GetNumVertices()); V* lp=&lim[0]; pr.Limit(&verts[8],lp);
    printf("minimal topo: refined v0=%.17g limit v0=%.17g (full-topology limit is -0.25)\n",verts[8].p[0],lim[0].p[0]);
  }
}
