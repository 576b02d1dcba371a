#include <CGAL/Simple_cartesian.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/subdivision_method_3.h>
#include <opensubdiv/far/topologyDescriptor.h>
#include <opensubdiv/far/primvarRefiner.h>
#include <cstdio>
#include <vector>
#include <cmath>
typedef CGAL::Simple_cartesian<double> K; typedef CGAL::Surface_mesh<K::Point_3> Mesh;
using namespace OpenSubdiv;
struct V { double p[3]; void Clear(void* =0){p[0]=p[1]=p[2]=0;} void AddWithWeight(V const&s,double w){for(int i=0;i<3;i++)p[i]+=w*s.p[i];} };
double run(bool loop, int nverts, double (*P)[3], int nf, int fsz, int* fv, int iters){
  Mesh m; std::vector<Mesh::Vertex_index> vi; for(int i=0;i<nverts;i++) vi.push_back(m.add_vertex(K::Point_3(P[i][0],P[i][1],P[i][2])));
  for(int f=0;f<nf;f++){ std::vector<Mesh::Vertex_index> fvv; for(int k=0;k<fsz;k++) fvv.push_back(vi[fv[f*fsz+k]]); auto fh=m.add_face(fvv); if(fh==Mesh::null_face()) printf("add_face %d failed\n",f);}
  namespace params = CGAL::parameters;
  if(loop) CGAL::Subdivision_method_3::Loop_subdivision(m, params::number_of_iterations(iters));
  else CGAL::Subdivision_method_3::CatmullClark_subdivision(m, params::number_of_iterations(iters));
  std::vector<int> nv(nf,fsz);
  Far::TopologyDescriptor d; d.numVertices=nverts; d.numFaces=nf; d.numVertsPerFace=&nv[0]; d.vertIndicesPerFace=fv;
  Sdc::Options o; o.SetVtxBoundaryInterpolation(Sdc::Options::VTX_BOUNDARY_EDGE_ONLY);
  auto* r=Far::TopologyRefinerFactory<Far::TopologyDescriptor>::Create(d, Far::TopologyRefinerFactory<Far::TopologyDescriptor>::Options(loop?Sdc::SCHEME_LOOP:Sdc::SCHEME_CATMARK,o));
  r->RefineUniform(Far::TopologyRefiner::UniformOptions(iters));
  std::vector<V> v(r->GetNumVerticesTotal()); for(int i=0;i<nverts;i++)for(int k=0;k<3;k++)v[i].p[k]=P[i][k];
  Far::PrimvarRefinerReal<double> pr(*r); V* s=&v[0];
  for(int l=1;l<=iters;l++){ V* dd=s+r->GetLevel(l-1).GetNumVertices(); pr.Interpolate(l,s,dd); s=dd; }
  int n=r->GetLevel(iters).GetNumVertices(); double maxd=0;
  printf("%s iters=%d: osd %d verts, cgal %d verts\n", loop?"Loop":"CC", iters, n, (int)m.number_of_vertices());
  for(int i=0;i<n;i++){ double best=1e9; for(auto vv: m.vertices()){ auto q=m.point(vv); double dx=0; for(int k=0;k<3;k++) dx+=(q[k]-s[i].p[k])*(q[k]-s[i].p[k]); best=std::min(best,dx);} maxd=std::max(maxd,std::sqrt(best)); }
  return maxd;
}
int main(){ setvbuf(stdout,0,_IONBF,0);
  double cv[8][3]={{-.5,-.5,.5},{.5,-.5,.5},{-.5,.6,.5},{.5,.5,.5},{-.5,.5,-.5},{.7,.5,-.5},{-.5,-.5,-.5},{.5,-.5,-.5}};
  int cf[24]={0,1,3,2, 2,3,5,4, 4,5,7,6, 6,7,1,0, 1,7,5,3, 6,0,2,4};
  printf("max dist %g\n", run(false,8,cv,6,4,cf,2));
  int of[16]={0,1,3,2, 2,3,5,4, 4,5,7,6, 6,7,1,0}; // open tube (boundary)
  printf("max dist (open tube, boundary) %g\n", run(false,8,cv,4,4,of,2));
  double P[6][3]={{1,0,0},{-1,0.1,0},{0,1,0.2},{0,-1,0},{0.1,0,1},{0,0,-1.3}};
  int T[24]={0,2,4, 2,1,4, 1,3,4, 3,0,4, 2,0,5, 1,2,5, 3,1,5, 0,3,5};
  printf("max dist %g\n", run(true,6,P,8,3,T,2));
  printf("max dist (open, 4 tris) %g\n", run(true,5,P,4,3,T,2));
  int qf[4]={0,1,3,2}; printf("max dist (single quad, corners) %g\n", run(false,4,cv,1,4,qf,2));
  int tf[3]={0,1,2}; printf("max dist (single tri) %g\n", run(true,3,P,1,3,tf,2));
}
