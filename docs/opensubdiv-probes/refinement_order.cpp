#include <opensubdiv/far/topologyDescriptor.h>
#include <opensubdiv/far/primvarRefiner.h>
#include <cstdio>
#include <vector>
using namespace OpenSubdiv;
typedef Far::TopologyDescriptor Desc;
Far::TopologyRefiner::UniformOptions UO(int l){Far::TopologyRefiner::UniformOptions u(l); u.fullTopologyInLastLevel=true; return u;}
struct V { double x,y,z; void Clear(void* =0){x=y=z=0;} void AddWithWeight(V const&s,double w){x+=w*s.x;y+=w*s.y;z+=w*s.z;} };
void dump(Far::TopologyRefiner* r, int maxl){
  for(int l=0;l<=maxl;l++){ auto const& L=r->GetLevel(l);
    printf("level %d: V=%d E=%d F=%d\n",l,L.GetNumVertices(),L.GetNumEdges(),L.GetNumFaces());
    if(l<=1){ for(int e=0;e<L.GetNumEdges();e++){auto ev=L.GetEdgeVertices(e); printf(" e%d(%d,%d)",e,ev[0],ev[1]);} printf("\n");
      for(int f=0;f<L.GetNumFaces();f++){auto fv=L.GetFaceVertices(f); printf(" f%d[",f); for(int i=0;i<fv.size();i++)printf("%d ",fv[i]); printf("]%s",L.IsFaceHole(f)?"H":"");} printf("\n");}
  }
}
int main(int argc,char**argv){
  // quad + pentagon + triangle, Catmark
  { int nv[]={4,5,3}; int vi[]={0,1,2,3, 1,4,5,6,2, 3,2,7};
    Desc d; d.numVertices=8; d.numFaces=3; d.numVertsPerFace=nv; d.vertIndicesPerFace=vi;
    Sdc::Options o; o.SetVtxBoundaryInterpolation(Sdc::Options::VTX_BOUNDARY_EDGE_ONLY);
    auto* r=Far::TopologyRefinerFactory<Desc>::Create(d, Far::TopologyRefinerFactory<Desc>::Options(Sdc::SCHEME_CATMARK,o));
    r->RefineUniform(UO(1)); printf("CATMARK default order\n"); dump(r,1);
    auto const& R=r->GetLevel(0);
    for(int f=0;f<3;f++){auto ch=R.GetFaceChildFaces(f); printf("face %d childfaces:",f); for(int i=0;i<ch.size();i++)printf(" %d",ch[i]); printf(" childvert %d\n",R.GetFaceChildVertex(f));}
    for(int e=0;e<R.GetNumEdges();e++) printf("edge %d childvert %d\n",e,R.GetEdgeChildVertex(e));
    for(int v=0;v<8;v++) printf("vert %d childvert %d\n",v,R.GetVertexChildVertex(v));
    delete r;
    Far::TopologyRefiner::UniformOptions uo=UO(1); uo.orderVerticesFromFacesFirst=true;
    r=Far::TopologyRefinerFactory<Desc>::Create(d, Far::TopologyRefinerFactory<Desc>::Options(Sdc::SCHEME_CATMARK,o));
    r->RefineUniform(uo); printf("CATMARK facesFirst\n"); dump(r,1);
  }
  { int nv[]={3,3}; int vi[]={0,1,2, 2,1,3};
    Desc d; d.numVertices=4; d.numFaces=2; d.numVertsPerFace=nv; d.vertIndicesPerFace=vi;
    Sdc::Options o;
    auto* r=Far::TopologyRefinerFactory<Desc>::Create(d, Far::TopologyRefinerFactory<Desc>::Options(Sdc::SCHEME_LOOP,o));
    r->RefineUniform(UO(1)); printf("LOOP default\n"); dump(r,1);
    auto const& R=r->GetLevel(0);
    for(int e=0;e<R.GetNumEdges();e++) printf("edge %d childvert %d\n",e,R.GetEdgeChildVertex(e));
    for(int v=0;v<4;v++) printf("vert %d childvert %d\n",v,R.GetVertexChildVertex(v));
    delete r;
  }
  // holes: 2x1 quads with face 1 hole
  { int nv[]={4,4}; int vi[]={0,1,4,3, 1,2,5,4}; int holes[]={1};
    Desc d; d.numVertices=6; d.numFaces=2; d.numVertsPerFace=nv; d.vertIndicesPerFace=vi; d.numHoles=1; d.holeIndices=holes;
    Sdc::Options o; o.SetVtxBoundaryInterpolation(Sdc::Options::VTX_BOUNDARY_EDGE_ONLY);
    auto* r=Far::TopologyRefinerFactory<Desc>::Create(d, Far::TopologyRefinerFactory<Desc>::Options(Sdc::SCHEME_CATMARK,o));
    r->RefineUniform(UO(2)); printf("HOLE\n"); dump(r,2);
    delete r;
  }
}
