// The point type the OpenSubdiv comparisons refine with
// Far::PrimvarRefinerReal<double>: three doubles with OpenSubdiv's Clear and
// AddWithWeight interface.
#ifndef TESSERA_OSD_POINT_HPP
#define TESSERA_OSD_POINT_HPP

struct Point {
    double p[3];
    void Clear(void* = nullptr) { p[0] = p[1] = p[2] = 0.0; }
    void AddWithWeight(Point const& s, double w) {
        for (int d = 0; d < 3; ++d) p[d] += w * s.p[d];
    }
};

#endif
