#include <vtkNew.h>
#include <vtkPolyData.h>
#include <vtkPoints.h>
#include <vtkCellArray.h>
#include <vtkLoopSubdivisionFilter.h>
#include <vtkButterflySubdivisionFilter.h>
#include <opensubdiv/far/topologyDescriptor.h>
#include <opensubdiv/far/primvarRefiner.h>
#include <cstdio>
#include <cstdlib>
#include <vector>
#include <cmath>
using namespace OpenSubdiv;
struct V { double p[3]; void Clear(void* =0){p[0]=p[1]=p[2]=0;} void AddWithWeight(V const&s,double w){for(int i=0;i<3;i++)p[i]+=w*s.p[i];} };
int main(int argc,char**argv){ int NV=atoi(argv[1]), NF=atoi(argv[2]);
  // octahedron-ish perturbed (valence 4) + open patch? use octahedron
  double P[6][3]={{1,0,0},{-1,0.1,0},{0,1,0.2},{0,-1,0},{0.1,0,1},{0,0,-1.3}};
  int T[8][3]={{0,2,4},{2,1,4},{1,3,4},{3,0,4},{2,0,5},{1,2,5},{3,1,5},{0,3,5}};
  vtkNew<vtkPoints> pts; pts->SetDataTypeToDouble(); for(int i=0;i<NV;i++) pts->InsertNextPoint(P[i]);
  vtkNew<vtkCellArray> ca; for(int f=0;f<NF;f++){auto& t=T[f];vtkIdType ids[3]={t[0],t[1],t[2]}; ca->InsertNextCell(3,ids);}
  vtkNew<vtkPolyData> pd; pd->SetPoints(pts); pd->SetPolys(ca);
  vtkNew<vtkLoopSubdivisionFilter> lf; lf->SetInputData(pd); lf->SetNumberOfSubdivisions(1); lf->Update();
  auto* out=lf->GetOutput(); printf("vtk loop: %lld pts\n",(long long)out->GetNumberOfPoints());
  // OSD
  int nv[8]={3,3,3,3,3,3,3,3}; int vi[24]; for(int i=0;i<NF;i++)for(int k=0;k<3;k++)vi[3*i+k]=T[i][k];
  Far::TopologyDescriptor d; d.numVertices=NV; d.numFaces=NF; d.numVertsPerFace=nv; d.vertIndicesPerFace=vi;
  Sdc::Options o; o.SetVtxBoundaryInterpolation(Sdc::Options::VTX_BOUNDARY_EDGE_ONLY);
  auto* r=Far::TopologyRefinerFactory<Far::TopologyDescriptor>::Create(d, Far::TopologyRefinerFactory<Far::TopologyDescriptor>::Options(Sdc::SCHEME_LOOP,o));
  Far::TopologyRefiner::UniformOptions uo(1); uo.fullTopologyInLastLevel=true; r->RefineUniform(uo);
  std::vector<V> v(r->GetNumVerticesTotal()); for(int i=0;i<NV;i++)for(int k=0;k<3;k++)v[i].p[k]=P[i][k];
  Far::PrimvarRefinerReal<double> pr(*r); V* s=&v[0]; V* dd=&v[NV]; pr.Interpolate(1,s,dd);
  // match order-independently: for each osd child vertex find nearest vtk point
  double maxd=0; int n1=r->GetLevel(1).GetNumVertices();
  for(int i=0;i<n1;i++){ double best=1e9; for(vtkIdType j=0;j<out->GetNumberOfPoints();j++){double q[3]; out->GetPoint(j,q); double dx=0; for(int k=0;k<3;k++) dx+=(q[k]-v[NV+i].p[k])*(q[k]-v[NV+i].p[k]); best=std::min(best,dx);} maxd=std::max(maxd,std::sqrt(best)); }
  printf("osd vs vtk loop max nearest dist = %g (n=%d)\n",maxd,n1);
  for(int i=0;i<0;i++){double q[3]; out->GetPoint(i,q); printf("vtk even %d: %.17g %.17g %.17g | osd %.17g %.17g %.17g\n",i,q[0],q[1],q[2],v[NV+i].p[0],v[NV+i].p[1],v[NV+i].p[2]);}
}
