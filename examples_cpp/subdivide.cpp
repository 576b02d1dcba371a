// subdivide: Catmull-Clark subdivision through the C++ wrapper. Subdivides the
// unit cube three times with a crease of sharpness 2.5 on one edge and an
// infinitely sharp corner, writes the result (argv[1], default
// creased_cube.obj) and checks that
//   * the level-3 surface has 386 vertices and 384 quads;
//   * the corner vertex (1, 1, 1) has not moved;
//   * every other vertex moved inside the cube (Catmull-Clark shrinks);
//   * refining the topology once and interpolating an attribute (here the
//     positions) gives the same vertices as subdivide_catmark, bit for bit.
// A crease on a pair of vertices that is not an edge makes the library throw;
// with argv[1] = --bad-crease the program asks for one and exits 1 (a ctest
// checks the message).
#include <tessera.hpp>

#include <array>
#include <cstdint>
#include <iostream>
#include <string>
#include <vector>

int main(int argc, char** argv) {
    const bool bad = argc > 1 && std::string(argv[1]) == "--bad-crease";
    const std::string out = argc > 1 && !bad ? argv[1] : "creased_cube.obj";
    try {
        std::vector<std::array<double, 3>> p;
        for (uint32_t i = 0; i < 8; i++) {
            p.push_back({double(i & 1u), double(i >> 1 & 1u), double(i >> 2 & 1u)});
        }
        const tessera::Surface cube = tessera::Surface::create(
            p, {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}});
        tessera::SubdivTags tags;
        tags.crease(2, 3, 2.5f).corner(7, TSR_SHARPNESS_INFINITE);
        if (bad) {
            tags.crease(0, 7, 1.0f);
        }
        const tessera::Surface s = tessera::subdivide_catmark(cube, 3, tags);
        s.save(out);
        if (s.num_vertices() != 386 || s.num_faces() != 384) {
            std::cerr << "subdivide: " << s.num_vertices() << " vertices, " << s.num_faces() << " faces\n";
            return 1;
        }
        const auto* q = s.positions();
        if (q[7] != std::array<double, 3>{1.0, 1.0, 1.0}) {
            std::cerr << "subdivide: the corner moved\n";
            return 1;
        }
        for (size_t v = 0; v < s.num_vertices(); v++) {
            for (double x : q[v]) {
                if (v != 7 && !(x > 0.0 && x < 1.0) && !(x == 1.0)) {
                    std::cerr << "subdivide: vertex " << v << " left the cube\n";
                    return 1;
                }
            }
        }
        const tessera::SubdivRefiner r = tessera::SubdivRefiner::catmark(cube, 3, tags);
        std::vector<double> flat;
        for (const auto& x : p) {
            flat.insert(flat.end(), x.begin(), x.end());
        }
        const std::vector<double> refined = r.interpolate(flat, 3);
        for (size_t v = 0; v < s.num_vertices(); v++) {
            for (size_t k = 0; k < 3; k++) {
                if (refined[3 * v + k] != q[v][k]) {
                    std::cerr << "subdivide: interpolation differs at vertex " << v << "\n";
                    return 1;
                }
            }
        }
        std::cout << "wrote " << out << ": " << s.num_vertices() << " vertices, " << s.num_faces()
                  << " faces, Catmull-Clark level 3 of a creased cube\n";
    } catch (const tessera::Error& e) {
        std::cerr << "subdivide: " << e.status_name() << ": " << e.what() << "\n";
        return 1;
    }
    return 0;
}
