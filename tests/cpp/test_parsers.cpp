// The construction-time parsers (mesh OBJ/PLY, spherical-harmonic coefficients) on bad input: each case gives
// an error naming the line/field, through the error-code path and as std::invalid_argument through the
// throwing API, never a crash or a silently wrong field. Good input round-trips exactly (17 digits).
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <string>

#include "tse3gnc/dynamics/gravity/mesh.hpp"
#include "tse3gnc/dynamics/gravity/sh_file.hpp"

namespace {

using namespace tse3gnc::gravity;

const char* kCubeObj =
    "v -1 -1 -1\nv 1 -1 -1\nv -1 1 -1\nv 1 1 -1\nv -1 -1 1\nv 1 -1 1\nv -1 1 1\nv 1 1 1\n"
    "f 5 6 8 7\nf 1 3 4 2\nf 3 7 8 4\nf 1 2 6 5\nf 2 4 8 6\nf 1 5 7 3\n";

std::string cube_ply(const std::string& vertex_count = "8", const std::string& extra_face = "") {
  std::string s = "ply\nformat ascii 1.0\ncomment cube\nelement vertex " + vertex_count +
                  "\nproperty float x\nproperty float y\nproperty float z\nelement face 6\n"
                  "property list uchar int vertex_indices\nend_header\n"
                  "-1 -1 -1\n1 -1 -1\n-1 1 -1\n1 1 -1\n-1 -1 1\n1 -1 1\n-1 1 1\n1 1 1\n"
                  "4 4 5 7 6\n4 0 2 3 1\n4 2 6 7 3\n4 0 1 5 4\n4 1 3 7 5\n";
  return s + (extra_face.empty() ? "4 0 4 6 2\n" : extra_face);
}

/// The error of an OBJ/PLY text, or "" when it parses and passes mesh_error.
std::string obj_error(const std::string& text) {
  const MeshResult r = parse_obj_text(text, "t.obj");
  return r ? mesh_error(r.mesh.vertices, r.mesh.faces) : r.error;
}
std::string ply_error(const std::string& text) {
  const MeshResult r = parse_ply_text(text, "t.ply");
  return r ? mesh_error(r.mesh.vertices, r.mesh.faces) : r.error;
}

#define EXPECT_ERROR(err, piece) EXPECT_NE((err).find(piece), std::string::npos) << (err)

TEST(Parsers, GoodMeshesParseAndPass) {
  double vol = 0;
  const MeshResult o = parse_obj_text(kCubeObj);
  ASSERT_TRUE(o) << o.error;
  EXPECT_EQ(o.mesh.faces.size(), 12u);
  EXPECT_EQ(mesh_error(o.mesh.vertices, o.mesh.faces, &vol), "");
  EXPECT_DOUBLE_EQ(vol, 8.0);
  const MeshResult p = parse_ply_text(cube_ply());
  ASSERT_TRUE(p) << p.error;
  EXPECT_EQ(p.mesh.faces, o.mesh.faces);
  EXPECT_EQ(p.mesh.vertices, o.mesh.vertices);
  // CRLF line ends, relative indices, i/t/n forms, extra vertex columns.
  const MeshResult c = parse_obj_text(
      "v 0 0 0 1\r\nv 1 0 0 1\r\nv 0 1 0\r\nv 0 0 1\r\nf -4/1/1 -2/2/2 -3\r\nf 1//1 2 4\r\nf 1 4 3\r\nf 2 3 "
      "4\r\n");
  ASSERT_TRUE(c) << c.error;
  EXPECT_EQ(mesh_error(c.mesh.vertices, c.mesh.faces), "");
  // 17 significant digits round-trip exactly.
  const MeshResult x = parse_obj_text("v 0.1 -2.5e-300 1.7976931348623157e308\n");
  ASSERT_TRUE(x);
  EXPECT_EQ(x.mesh.vertices[0].x(), 0.1);
  EXPECT_EQ(x.mesh.vertices[0].y(), -2.5e-300);
  EXPECT_EQ(x.mesh.vertices[0].z(), 1.7976931348623157e308);
}

TEST(Parsers, ObjBadInputNamesTheLine) {
  EXPECT_ERROR(obj_error("v 0 0 0\nv 1 0\n"), "line 2: expected 'v x y z'");           // truncated
  EXPECT_ERROR(obj_error("v 0 0 0\nv 1 0 nan\n"), "line 2: vertex coordinate 'nan'");  // NaN
  EXPECT_ERROR(obj_error("v inf 0 0\n"), "'inf' is not a finite number");
  EXPECT_ERROR(obj_error("v 1e999 0 0\n"), "'1e999' is not a finite number");  // overflow
  EXPECT_ERROR(obj_error("v 0x1p3 0 0\n"), "is not a finite number");          // hex is not OBJ
  EXPECT_ERROR(obj_error("v 1.5abc 0 0\n"), "'1.5abc'");                       // trailing garbage
  EXPECT_ERROR(obj_error("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n"), "line 4: face index 4 refers to no vertex");
  EXPECT_ERROR(obj_error("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 -4\n"), "face index -4");
  EXPECT_ERROR(obj_error("v 0 0 0\nf 0 1 1\n"), "face index 0");
  EXPECT_ERROR(obj_error("v 0 0 0\nf 1 99999999999999999999 1\n"), "bad face index");  // beyond 64 bits
  EXPECT_ERROR(obj_error("v 0 0 0\nf 1 x 1\n"), "bad face index 'x'");
  EXPECT_ERROR(obj_error("v 0 0 0\nv 1 0 0\nf 1 2\n"), "at least 3 vertices");
  // Parses, but is no gravity mesh.
  const std::string cube(kCubeObj);
  EXPECT_ERROR(obj_error(cube.substr(0, cube.rfind("f "))), "not closed");  // a face missing
  EXPECT_ERROR(obj_error(cube + "f 1 2 6\n"), "same direction");            // non-manifold edge
  EXPECT_ERROR(obj_error("v 0 0 0\nv 1 0 0\nv 2 0 0\nv 0 1 0\nf 1 2 3\nf 1 2 4\nf 2 3 4\nf 1 3 4\n"),
               "zero area");
  EXPECT_ERROR(obj_error("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"), "at least 4 vertices");
  EXPECT_ERROR(obj_error("v 0 0 0\nv 1e200 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n"),
               "magnitude >= 1e100");
  // Two copies of a tetrahedron with opposite orientations cancel: zero volume, not a field.
  EXPECT_ERROR(obj_error("v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n"
                         "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 5 6 7\nf 5 8 6\nf 5 7 8\nf 6 8 7\n"),
               "volume");
  EXPECT_EQ(obj_error(""), "vertices: a closed mesh needs at least 4 vertices");
}

TEST(Parsers, PlyBadInputNamesTheLine) {
  EXPECT_EQ(ply_error(cube_ply()), "");
  // A gigabyte vertex count: an error at the end of the data, no allocation of that size.
  EXPECT_ERROR(ply_error(cube_ply("1000000000")),
               "line 19: element 'vertex' item 8 of 1000000000: more values");
  EXPECT_ERROR(ply_error(cube_ply("2147483648")), "is not an integer in [0, 2^31 - 1]");
  EXPECT_ERROR(ply_error(cube_ply("-1")), "count '-1'");
  const std::string p = cube_ply();
  EXPECT_ERROR(ply_error(p.substr(0, p.size() - 10)), "file ends inside element 'face' item 5");  // truncated
  EXPECT_ERROR(ply_error(p.substr(0, p.find("end_header"))), "no 'end_header'");
  EXPECT_ERROR(ply_error(cube_ply("8", "4000000000 0 4 6 2\n")), "count '4000000000'");  // giant list
  EXPECT_ERROR(ply_error(cube_ply("8", "5 0 4 6 2\n")), "fewer than its 5 values");
  EXPECT_ERROR(ply_error(cube_ply("8", "4 0 4 6 8\n")),
               "line 24: element 'face' item 5 of 6: vertex index '8' "
               "outside [0, 7]");
  EXPECT_ERROR(ply_error(cube_ply("8", "4 0 4 6 -1\n")), "vertex index '-1'");
  EXPECT_ERROR(ply_error(cube_ply("8", "4 0 4 6 2 7\n")), "more values than the header's properties");
  EXPECT_ERROR(ply_error(cube_ply("8", "2 0 4\n")), "at least 3 vertex indices");
  EXPECT_ERROR(ply_error(cube_ply("8", "4 0 4 6 2\n1 2 3\n")), "data after the last element");
  std::string nan = p;
  nan.replace(nan.find("\n1 1 1\n"), 6, "\n1 nan 1");
  EXPECT_ERROR(ply_error(nan), "line 18: element 'vertex' item 7 of 8: property 'y' value 'nan'");
  std::string bin = p;
  bin.replace(bin.find("ascii"), 5, "binary_little_endian");
  EXPECT_ERROR(ply_error(bin), "only 'format ascii 1.0'");
  EXPECT_ERROR(ply_error("plyx\n"), "does not start with 'ply'");
  EXPECT_ERROR(ply_error(""), "empty file");
  std::string noz = p;
  noz.replace(noz.find("property float z"), 16, "property float w");
  EXPECT_ERROR(ply_error(noz), "needs properties x, y, z");
  std::string badtype = p;
  badtype.replace(badtype.find("float x"), 5, "quad ");
  EXPECT_ERROR(ply_error(badtype), "unknown property type 'quad'");
  // Parses, but is no gravity mesh: a face missing (6 faces declared, 5 given as a closed set: the count
  // says 5 and the last quad is gone).
  std::string open = p;
  open.replace(open.find("element face 6"), 14, "element face 5");
  open = open.substr(0, open.rfind("4 0 4 6 2"));
  EXPECT_ERROR(ply_error(open), "not closed");
}

TEST(Parsers, ShBadInputNamesTheLine) {
  const std::string head = "r_ref 282.5\nmu 5.2\nnormalized 1\n";
  auto err = [](const std::string& text, int max_degree = -1) {
    return parse_sh_text(text, "t.txt", max_degree).error;
  };
  const ShResult good = parse_sh_text(head + "2 0 -0.0125 0\n2, 2, 0.008, -0.001, 1e-9, 1e-9\n");
  ASSERT_TRUE(good) << good.error;
  EXPECT_EQ(good.coefficients.degree(), 2);
  EXPECT_EQ(good.coefficients.C(0, 0), 1.0);
  EXPECT_EQ(good.coefficients.C(2, 2), 0.008);
  EXPECT_EQ(good.coefficients.S(2, 2), -0.001);
  EXPECT_ERROR(err(head + "2 0 nan 0\n"), "line 4: Cnm 'nan' is not a finite number");
  EXPECT_ERROR(err(head + "2 0 0.1 inf\n"), "Snm 'inf'");
  EXPECT_ERROR(err(head + "2 0 0.1\n"), "line 4: expected 'n m Cnm Snm'");  // truncated row
  EXPECT_ERROR(err(head + "2\n"), "expected 'n m Cnm Snm'");
  EXPECT_ERROR(err(head + "1e300 0 0.1 0\n"), "degree n '1e300' is not an integer");  // no UB cast
  EXPECT_ERROR(err(head + "2.5 0 0.1 0\n"), "degree n '2.5'");
  EXPECT_ERROR(err(head + "2 -1 0.1 0\n"), "order m '-1'");
  EXPECT_ERROR(err(head + "2 3 0.1 0\n"), "0 <= m <= n");
  EXPECT_ERROR(err(head + "100000000 0 0.1 0\n"), "exceeds the reader's limit 360");  // no 1e17-byte table
  EXPECT_EQ(err(head + "100000000 0 0.1 0\n", 10), "");                               // truncated away
  EXPECT_ERROR(err(head + "2 0 0.1 0\n2 0 0.2 0\n"), "line 5: (n, m) = (2, 0) given twice (first on line 4)");
  EXPECT_ERROR(err(head + "mu 5.3\n"), "line 4: mu given twice (first on line 2)");
  EXPECT_ERROR(err("r_ref inf\n"), "r_ref must be a finite number, got 'inf'");
  EXPECT_ERROR(err("r_ref 1e999\n"), "r_ref must be a finite number");
  EXPECT_ERROR(err("mu 5abc\n"), "mu must be a finite number, got '5abc'");
  EXPECT_ERROR(err("mu -5\n"), "mu must be > 0");
  EXPECT_ERROR(err("normalized maybe\n"), "normalized must be 0/1/true/false");
  EXPECT_ERROR(err("density 2\n"), "unknown keyword 'density'");
  EXPECT_ERROR(err("mu\n"), "keyword 'mu' without a value");
  EXPECT_ERROR(err("mu 5.2\nnormalized 0\n"), "missing 'r_ref' header");
  EXPECT_ERROR(err(""), "missing 'r_ref' header");
}

TEST(Parsers, ThrowingApiCarriesTheSameMessage) {
  const std::string obj = ::testing::TempDir() + "/parsers_bad.obj";
  {
    std::ofstream f(obj);
    f << "v 0 0 0\nv 1 0 nan\n";
  }
  try {
    read_mesh(obj);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), parse_obj_text("v 0 0 0\nv 1 0 nan\n", obj).error);
  }
  EXPECT_FALSE(try_read_mesh(obj + ".missing.obj"));
  EXPECT_ERROR(try_read_mesh(obj + ".missing.obj").error, "cannot open mesh file");
  EXPECT_THROW(read_obj(obj + ".missing"), std::invalid_argument);
  EXPECT_THROW(read_ply(obj), std::invalid_argument);  // an OBJ read as PLY
  const std::vector<Eigen::Vector3d> V(3, Eigen::Vector3d::Zero());
  EXPECT_THROW(check_mesh(V, {}), std::invalid_argument);
  const std::string sh = ::testing::TempDir() + "/parsers_bad_sh.txt";
  {
    std::ofstream f(sh);
    f << "r_ref 1\nmu 1\nnormalized 1\n2 0 nan 0\n";
  }
  EXPECT_THROW(read_sh_file(sh), std::invalid_argument);
  EXPECT_ERROR(try_read_sh_file(sh).error, "line 4: Cnm 'nan'");
  EXPECT_ERROR(try_read_sh_file(sh + ".missing").error, "cannot open coefficient file");
  std::remove(obj.c_str());
  std::remove(sh.c_str());
}

}  // namespace
