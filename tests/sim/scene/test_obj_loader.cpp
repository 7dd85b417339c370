#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <unistd.h>

#include "apm/sim/obj_loader.hpp"

namespace {

std::string writeTemp(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() / ("apm_test_" + std::to_string(::getpid()) + "_" + name);
  std::ofstream(path) << text;
  return path.string();
}

std::string errorOf(const std::string& text) {
  std::istringstream in(text);
  try {
    (void)apm::sim::parseObj(in, "t.obj");
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(ObjLoader, ReadsQuadsNegativeIndicesAndSlashForms) {
  const std::string obj =
      "# a unit cube's bottom and top, written three ways\n"
      "mtllib cube.mtl\no cube\n"
      "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n"
      "vt 0 0\nvt 1 0\nvt 1 1\nvn 0 0 1\n"
      "f 1/1/1 4/2/1 3/3/1 2/1/1\n"  // quad, v/vt/vn
      "v 0 0 1\r\nv 1 0 1\nv 1 1 1\nv 0 1 1 1.0\n"
      "s off\nusemtl m\n"
      "f -4//1 -3//1 -2//1 -1//1  # quad by negative indices, v//vn\n"
      "f 1/1 2/2 6/3\n"             // v/vt
      "f 1 6 5\n";
  const std::string path = writeTemp("cube.obj", obj);
  const auto mesh = apm::sim::loadObjMesh(path, 2.0);
  ASSERT_EQ(mesh.vertices.size(), 8u);
  ASSERT_EQ(mesh.triangles.size(), 6u);
  EXPECT_EQ(mesh.triangles[0], Eigen::Vector3i(0, 3, 2));
  EXPECT_EQ(mesh.triangles[1], Eigen::Vector3i(0, 2, 1));
  EXPECT_EQ(mesh.triangles[2], Eigen::Vector3i(4, 5, 6));
  EXPECT_EQ(mesh.triangles[3], Eigen::Vector3i(4, 6, 7));
  EXPECT_EQ(mesh.triangles[4], Eigen::Vector3i(0, 1, 5));
  EXPECT_EQ(mesh.vertices[6], Eigen::Vector3f(2, 2, 2));  // scaled

  const auto model = apm::sim::makeMeshObjectModel("my_cube", mesh, 0.1);
  EXPECT_EQ(model.parts.size(), 1u);
  EXPECT_EQ(model.parts[0].kind, apm::sim::PartKind::Mesh);
  const auto b = apm::sim::modelAabb(model, Eigen::Isometry3d::Identity());
  EXPECT_EQ(b.min_m, Eigen::Vector3d(-1, -1, 0));
  EXPECT_EQ(b.max_m, Eigen::Vector3d(1, 1, 2));
  apm::sim::ObjectCatalog catalog;
  catalog.add(model);
  EXPECT_NE(catalog.find("my_cube"), nullptr);
  std::filesystem::remove(path);
}

TEST(ObjLoader, BrokenFilesNameTheLine) {
  EXPECT_EQ(errorOf("v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 x 0\nf 1 2 3\n"),
            "t.obj:4: bad vertex coordinate 'x'");
  EXPECT_EQ(errorOf("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2\n"), "t.obj:4: face needs at least 3 vertices, got 2");
  EXPECT_EQ(errorOf("v 0 0 0\nv 1 0 0\nv 0 1 0\n\nf 1 2 4\n"),
            "t.obj:5: vertex index 4 out of range (3 vertices)");
  EXPECT_EQ(errorOf("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n"), "t.obj:4: bad face vertex '0'");
  EXPECT_EQ(errorOf("v 0 0 0\nv 1 0 0\nf -1 -2 -3\n"), "t.obj:3: relative index -3 before the first vertex");
  EXPECT_EQ(errorOf("v 0 0\n"), "t.obj:1: vertex needs 3 coordinates (optionally w), got 2");
  EXPECT_EQ(errorOf("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1/a 2 3x\n"), "t.obj:4: bad face vertex '3x'");
  EXPECT_EQ(errorOf("v 0 0 0\n"), "t.obj:1: no faces in file");

  const std::string path = writeTemp("broken.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 three\n");
  try {
    (void)apm::sim::loadObjMesh(path);
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), path + ":4: bad face vertex 'three'");
  }
  std::filesystem::remove(path);
  EXPECT_THROW((void)apm::sim::loadObjMesh("/nonexistent/x.obj"), std::runtime_error);
}

}  // namespace
