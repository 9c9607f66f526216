// The OBJ reader: v and f lines, polygons, negative and v/t/n indices, errors with file:line.

#include "scene/obj_reader.h"

#include <gtest/gtest.h>

TEST(ObjReader, TrianglesPolygonsAndIndexForms) {
  const ct::TriangleMesh m = ct::parseObj(
      "# a pentagon and a triangle\n"
      "o thing\nv 0 0 0\nv 1 0 0\nv 1.5 1 0\nv 0.5 2 0\nv -0.5 1 0 1.0\n"
      "vn 0 0 1\nvt 0 0\n"
      "f 1 2 3 4 5\n"
      "f -1/1/1 -2//1 -3/1\n",
      "m.obj");
  ASSERT_EQ(m.vertices.size(), 5u);
  EXPECT_EQ(m.vertices[2], ct::Vec3(1.5, 1, 0));
  // A fan around the first vertex: (0,1,2), (0,2,3), (0,3,4), then the negative-index face.
  ASSERT_EQ(m.triangles.size(), 4u);
  EXPECT_EQ(m.triangles[0], (std::array<std::uint32_t, 3>{0, 1, 2}));
  EXPECT_EQ(m.triangles[2], (std::array<std::uint32_t, 3>{0, 3, 4}));
  EXPECT_EQ(m.triangles[3], (std::array<std::uint32_t, 3>{4, 3, 2}));
}

TEST(ObjReader, ErrorsNameFileAndLine) {
  auto message = [](const std::string& text) {
    try {
      ct::parseObj(text, "bad.obj");
    } catch (const ct::ObjError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message("v 0 0 0\nv 1 0\n"),
            "bad.obj:2: a vertex needs 3 coordinates (`v x y z`), got 2");
  EXPECT_EQ(message("v 0 0 x\n"), "bad.obj:1: vertex coordinate `x` is not a finite number");
  EXPECT_EQ(message("v 0 0 1e999\n"),
            "bad.obj:1: vertex coordinate `1e999` is not a finite number");
  EXPECT_EQ(message("v 0 0 0\n\nf 1 2\n"), "bad.obj:3: a face needs at least 3 vertices, got 2");
  EXPECT_EQ(message("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n"),
            "bad.obj:4: vertex index 4 is out of range (3 vertices so far)");
  EXPECT_EQ(message("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 -4\n"),
            "bad.obj:4: vertex index -4 is out of range (3 vertices so far)");
  EXPECT_EQ(message("v 0 0 0\nf 0 1 1\n"), "bad.obj:2: bad vertex index `0`");
  EXPECT_EQ(message("f a b c\n"), "bad.obj:1: bad vertex index `a`");
}

TEST(ObjReader, MissingFile) {
  try {
    ct::readObj("/nonexistent/mesh.obj");
    FAIL();
  } catch (const ct::ObjError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("/nonexistent/mesh.obj: cannot open mesh file", 0), 0u);
  }
}
