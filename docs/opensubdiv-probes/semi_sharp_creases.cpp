#include <opensubdiv/far/topologyDescriptor.h>
#include <opensubdiv/far/primvarRefiner.h>
#include <cstdio>
#include <cmath>
#include <vector>
using namespace OpenSubdiv;
typedef Far::TopologyDescriptor Desc;
struct V { double p[3]; void Clear(void* =0){p[0]=p[1]=p[2]=0;} void AddWithWeight(V const&s,double w){for(int i=0;i<3;i++)p[i]+=w*s.p[i];} };
int main(){ setvbuf(stdout,0,_IONBF,0);
  // 4x4 quads grid, 5x5 verts, vertex id = i + 5*j
  std::vector<V> P(25); for(int j=0;j<5;j++)for(int i=0;i<5;i++){V&v=P[i+5*j]; v.p[0]=i; v.p[1]=j; v.p[2]=std::sin(1.3*i+0.7*j*j);}
  std::vector<int> nv(16,4), vi; for(int j=0;j<4;j++)for(int i=0;i<4;i++){int a=i+5*j; vi.insert(vi.end(),{a,a+1,a+6,a+5});}
  // crease along row j=2: edges (10,11),(11,12),(12,13),(13,14); semi-sharp
  for(int method=0;method<2;method++){
  int pairs[]={11,12, 12,13}; float sh[]={0.5f, method?2.5f:0.5f};
  Desc d; d.numVertices=25; d.numFaces=16; d.numVertsPerFace=&nv[0]; d.vertIndicesPerFace=&vi[0]; d.numCreases=2; d.creaseVertexIndexPairs=pairs; d.creaseWeights=sh;
  Sdc::Options o; o.SetVtxBoundaryInterpolation(Sdc::Options::VTX_BOUNDARY_EDGE_ONLY); if(method) o.SetCreasingMethod(Sdc::Options::CREASE_CHAIKIN);
  auto* r=Far::TopologyRefinerFactory<Desc>::Create(d, Far::TopologyRefinerFactory<Desc>::Options(Sdc::SCHEME_CATMARK,o));
  Far::TopologyRefiner::UniformOptions uo(1); uo.fullTopologyInLastLevel=true; r->RefineUniform(uo);
  std::vector<V> buf(r->GetNumVerticesTotal()); for(int i=0;i<25;i++) buf[i]=P[i];
  Far::PrimvarRefinerReal<double> pr(*r); V* s=&buf[0]; V* dd=&buf[25]; pr.Interpolate(1,s,dd);
  auto const& L0=r->GetLevel(0); auto const& L1=r->GetLevel(1);
  auto cen=[&](int f){V c; c.Clear(); auto fv=L0.GetFaceVertices(f); for(int k=0;k<4;k++) c.AddWithWeight(P[fv[k]],0.25); return c;};
  auto lin=[&](V a,double wa,V b,double wb){V c; c.Clear(); c.AddWithWeight(a,wa); c.AddWithWeight(b,wb); return c;};
  // edge (11,12), s=0.5
  int e=-1; for(int k=0;k<L0.GetNumEdges();k++){auto ev=L0.GetEdgeVertices(k); if((ev[0]==11&&ev[1]==12)||(ev[0]==12&&ev[1]==11)) e=k;}
  auto ef=L0.GetEdgeFaces(e); V f0=cen(ef[0]), f1=cen(ef[1]);
  V smooth; smooth.Clear(); smooth.AddWithWeight(P[11],.25); smooth.AddWithWeight(P[12],.25); smooth.AddWithWeight(f0,.25); smooth.AddWithWeight(f1,.25);
  V mid=lin(P[11],.5,P[12],.5); double sv=0.5f; V expE=lin(mid,sv,smooth,1-sv);
  V gotE=buf[25+L0.GetEdgeChildVertex(e)];
  printf("method %d edge(11,12) s=0.5: got z=%.17g exp z=%.17g diff=%g\n",method,gotE.p[2],expE.p[2],fabs(gotE.p[2]-expE.p[2]));
  // vertex 12: crease (s 0.5 & 0.5 uniform) -> w=0.5 blend crease/smooth ; chaikin (0.5,2.5): child sharp: e(11,12): 0.75*.5+.25*2.5-1=0 -> 0 ; e(12,13): .75*2.5+.25*.5-1=1.0 -> child rule Dart? 
  auto ve=L0.GetVertexEdges(12); auto vf=L0.GetVertexFaces(12); int n=ve.size();
  V sm; sm.Clear(); for(int k=0;k<n;k++){auto ev=L0.GetEdgeVertices(ve[k]); int o2=ev[0]==12?ev[1]:ev[0]; sm.AddWithWeight(P[o2],1.0/(n*n)); sm.AddWithWeight(cen(vf[k]),1.0/(n*n));} sm.AddWithWeight(P[12],(n-2.0)/n);
  V cr; cr.Clear(); cr.AddWithWeight(P[11],.125); cr.AddWithWeight(P[13],.125); cr.AddWithWeight(P[12],.75);
  double w = method? (0.5f)/1.0 /* only e(11,12) transitions to 0 */ : 0.5;
  V expV=lin(cr,w,sm,1-w); V gotV=buf[25+L0.GetVertexChildVertex(12)];
  printf("method %d vertex 12: got z=%.17g exp z=%.17g diff=%g ; child rule=%d\n",method,gotV.p[2],expV.p[2],fabs(gotV.p[2]-expV.p[2]),(int)L1.GetVertexRule(L0.GetVertexChildVertex(12)));
  auto ve1=L1.GetVertexEdges(L0.GetVertexChildVertex(12)); printf("  child edge sharpness at v12:"); for(int k=0;k<ve1.size();k++) printf(" %g",L1.GetEdgeSharpness(ve1[k])); printf("\n");
  delete r; }
}
