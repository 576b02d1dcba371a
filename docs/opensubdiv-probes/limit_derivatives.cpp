#include <opensubdiv/far/topologyDescriptor.h>
#include <opensubdiv/far/primvarRefiner.h>
#include <opensubdiv/far/patchTableFactory.h>
#include <opensubdiv/far/patchMap.h>
#include <opensubdiv/far/ptexIndices.h>
#include <cstdio>
#include <vector>
using namespace OpenSubdiv;
typedef Far::TopologyDescriptor Desc;
struct V { double p[3]; void Clear(void* =0){p[0]=p[1]=p[2]=0;} void AddWithWeight(V const&s,double w){for(int i=0;i<3;i++)p[i]+=w*s.p[i];} };
int main(){ setvbuf(stdout,0,_IONBF,0);
  { // edge order test
    int nv[]={4,4}; int vi[]={4,5,6,7, 0,1,5,4}; Desc d; d.numVertices=8; d.numFaces=2; d.numVertsPerFace=nv; d.vertIndicesPerFace=vi;
    Sdc::Options o; o.SetVtxBoundaryInterpolation(Sdc::Options::VTX_BOUNDARY_EDGE_ONLY);
    auto* r=Far::TopologyRefinerFactory<Desc>::Create(d, Far::TopologyRefinerFactory<Desc>::Options(Sdc::SCHEME_CATMARK,o));
    auto const& L=r->GetLevel(0); for(int e=0;e<L.GetNumEdges();e++){auto ev=L.GetEdgeVertices(e); printf(" e%d(%d,%d)",e,ev[0],ev[1]);} printf("\n");
    for(int f=0;f<2;f++){auto fe=L.GetFaceEdges(f); printf("f%d edges:",f); for(int i=0;i<4;i++)printf(" %d",fe[i]); printf("\n");}
    auto ve=L.GetVertexEdges(5); printf("v5 edges:"); for(int i=0;i<ve.size();i++)printf(" %d",ve[i]); auto vf=L.GetVertexFaces(5); printf(" faces:"); for(int i=0;i<vf.size();i++)printf(" %d",vf[i]); printf("\n");
    delete r;
  }
  // cube
  double cv[8][3]={{-.5,-.5,.5},{.5,-.5,.5},{-.5,.5,.5},{.5,.5,.5},{-.5,.5,-.5},{.5,.5,-.5},{-.5,-.5,-.5},{.5,-.5,-.5}};
  int nv[6]={4,4,4,4,4,4}; int vi[24]={0,1,3,2, 2,3,5,4, 4,5,7,6, 6,7,1,0, 1,7,5,3, 6,0,2,4};
  Desc d; d.numVertices=8; d.numFaces=6; d.numVertsPerFace=nv; d.vertIndicesPerFace=vi;
  Sdc::Options o; o.SetVtxBoundaryInterpolation(Sdc::Options::VTX_BOUNDARY_EDGE_ONLY);
  Far::TopologyRefinerFactory<Desc>::Options fo(Sdc::SCHEME_CATMARK,o);
  auto* r=Far::TopologyRefinerFactory<Desc>::Create(d, fo);
  Far::TopologyRefiner::UniformOptions uo(2); uo.fullTopologyInLastLevel=true; r->RefineUniform(uo);
  std::vector<V> verts(r->GetNumVerticesTotal()); for(int i=0;i<8;i++) for(int k=0;k<3;k++) verts[i].p[k]=cv[i][k];
  Far::PrimvarRefinerReal<double> pr(*r); V* src=&verts[0];
  for(int l=1;l<=2;l++){ V* dst=src+r->GetLevel(l-1).GetNumVertices(); pr.Interpolate(l,src,dst); src=dst; }
  int nL=r->GetLevel(2).GetNumVertices(); std::vector<V> lim(nL), t1(nL), t2(nL);
  pr.Limit(src,lim,t1,t2);
  // level2 vertex index: default order vertices first; child of base vertex 0 is 0 at each level; face0 child vertex at level1 = 8 -> at level2 = 8
  printf("level1 v0=%.17g %.17g %.17g\n", verts[8].p[0],verts[8].p[1],verts[8].p[2]);
  printf("limit(L2 v0)=%.17g %.17g %.17g tan1=%.6g %.6g %.6g\n",lim[0].p[0],lim[0].p[1],lim[0].p[2],t1[0].p[0],t1[0].p[1],t1[0].p[2]);
  printf("limit(L2 v8 = face0 centre)=%.17g %.17g %.17g\n",lim[8].p[0],lim[8].p[1],lim[8].p[2]);
  delete r;
  // adaptive patches
  r=Far::TopologyRefinerFactory<Desc>::Create(d, fo);
  Far::PatchTableFactory::Options po(10); po.SetPatchPrecision<double>(); po.SetEndCapType(Far::PatchTableFactory::Options::ENDCAP_GREGORY_BASIS);
  r->RefineAdaptive(po.GetRefineAdaptiveOptions());
  Far::PatchTable const* pt=Far::PatchTableFactory::Create(*r,po);
  int nRef=r->GetNumVerticesTotal(), nLoc=pt->GetNumLocalPoints();
  std::vector<V> pv(nRef+nLoc); for(int i=0;i<8;i++) for(int k=0;k<3;k++) pv[i].p[k]=cv[i][k];
  Far::PrimvarRefinerReal<double> pr2(*r); src=&pv[0];
  for(int l=1;l<=r->GetMaxLevel();l++){ V* dst=src+r->GetLevel(l-1).GetNumVertices(); pr2.Interpolate(l,src,dst); src=dst; }
  if(nLoc) pt->GetLocalPointStencilTable<double>()->UpdateValues(&pv[0],&pv[nRef]);
  Far::PatchMap pm(*pt); Far::PtexIndices pti(*r);
  double uvs[][2]={{0.5,0.5},{0,0},{0.25,0.7}};
  for(auto& uv:uvs){ auto* h=pm.FindPatch(pti.GetFaceId(0),uv[0],uv[1]); double w[20],wu[20],wv[20];
    pt->EvaluateBasis<double>(*h,uv[0],uv[1],w,wu,wv); auto cvs=pt->GetPatchVertices(*h);
    V P,Du,Dv; P.Clear();Du.Clear();Dv.Clear(); for(int i=0;i<cvs.size();i++){P.AddWithWeight(pv[cvs[i]],w[i]);Du.AddWithWeight(pv[cvs[i]],wu[i]);Dv.AddWithWeight(pv[cvs[i]],wv[i]);}
    printf("patch face0 (%g,%g): P=%.17g %.17g %.17g Du=%.9g %.9g %.9g ncv=%d type=%d\n",uv[0],uv[1],P.p[0],P.p[1],P.p[2],Du.p[0],Du.p[1],Du.p[2],cvs.size(),(int)pt->GetPatchDescriptor(*h).GetType());}
}
