// Loading meshes with assimp (STL, DAE, OBJ, PLY from ../shared/data) and resolving URIs.
#include "scene/mesh_loader.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>

#include "mesh_checks.h"

namespace tandem::scene {
namespace {
namespace fs = std::filesystem;

const fs::path kData = TANDEM_SHARED_DATA_DIR;
const fs::path kRobots = kData / "robots-example-robot-data";
const fs::path kStones = kData / "stones-augmented-stacking";

Eigen::Vector3f Size(const TriMesh& m) { return m.Bounds().sizes(); }

fs::path WriteTemp(const std::string& name, const std::string& text) {
  const fs::path p = fs::temp_directory_path() / ("tandem_scene_test_" + std::to_string(getpid()));
  fs::create_directories(p);
  std::ofstream(p / name) << text;
  return p / name;
}

// A tetrahedron 10 x 20 (up) x 5 units; the unit and up axis vary per test.
std::string Tetrahedron(const std::string& unit_m, const std::string& up) {
  return R"(<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset><unit name="u" meter=")" +
         unit_m + R"("/><up_axis>)" + up + R"(</up_axis></asset>
  <library_geometries><geometry id="tet"><mesh>
    <source id="pos"><float_array id="pos-a" count="12">0 0 0 10 0 0 0 0 -5 0 20 0</float_array>
      <technique_common><accessor source="#pos-a" count="4" stride="3">
        <param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/>
      </accessor></technique_common></source>
    <vertices id="vtx"><input semantic="POSITION" source="#pos"/></vertices>
    <triangles count="4"><input semantic="VERTEX" source="#vtx" offset="0"/>
      <p>0 2 1 0 1 3 0 3 2 1 2 3</p></triangles>
  </mesh></geometry></library_geometries>
  <library_visual_scenes><visual_scene id="s"><node id="n"><instance_geometry url="#tet"/></node>
  </visual_scene></library_visual_scenes>
  <scene><instance_visual_scene url="#s"/></scene>
</COLLADA>)";
}

TEST(MeshLoaderTest, ColladaUnitAndYUpAreApplied) {
  const TriMesh m = LoadMeshFile(WriteTemp("tet_cm_yup.dae", Tetrahedron("0.01", "Y_UP")));
  // Centimetres to metres, and the file's up (+y) becomes +z; its +z becomes -y.
  const Eigen::AlignedBox3f b = m.Bounds();
  EXPECT_LT(b.min().cwiseAbs().maxCoeff(), 1e-6f) << b.min().transpose();
  EXPECT_LT((b.max() - Eigen::Vector3f(0.1f, 0.05f, 0.2f)).cwiseAbs().maxCoeff(), 1e-6f)
      << b.max().transpose();
  EXPECT_EQ(m.triangle_count(), 4u);
}

TEST(MeshLoaderTest, ColladaZUpIsKeptAsWritten) {
  const TriMesh m = LoadMeshFile(WriteTemp("tet_mm_zup.dae", Tetrahedron("0.001", "Z_UP")));
  const Eigen::AlignedBox3f b = m.Bounds();
  EXPECT_NEAR(b.min().z(), -0.005f, 1e-6f);
  EXPECT_NEAR(b.max().x(), 0.010f, 1e-6f);
  EXPECT_NEAR(b.max().y(), 0.020f, 1e-6f);
}

TEST(MeshLoaderTest, RealColladaAgreesWithItsCollisionStl) {
  // The Panda's base: its visual DAE (Z_UP, metres) and collision STL share the link frame.
  const fs::path dir = kRobots / "robots/panda_description/meshes";
  const TriMesh dae = LoadMeshFile(dir / "visual/link0.dae");
  const TriMesh stl = LoadMeshFile(dir / "collision/link0.stl");
  EXPECT_GT(dae.triangle_count(), 100u);
  const Eigen::AlignedBox3f a = dae.Bounds(), b = stl.Bounds();
  // Collision hulls are a few millimetres larger than the visuals.
  EXPECT_LT((a.min() - b.min()).cwiseAbs().maxCoeff(), 0.02f)
      << a.min().transpose() << " vs " << b.min().transpose();
  EXPECT_LT((a.max() - b.max()).cwiseAbs().maxCoeff(), 0.02f)
      << a.max().transpose() << " vs " << b.max().transpose();
  EXPECT_GT(a.sizes().z(), 0.1f);  // tall along z: not turned into assimp's y-up
  EXPECT_GT(testing::NormalAgreement(dae), 0.95);
}

TEST(MeshLoaderTest, ObjWithMissingTextureLoadsUntexturedWithUvs) {
  const TriMesh mug = LoadMeshFile(kData / "ycb-objects/025_mug/textured.obj");
  EXPECT_EQ(mug.triangle_count(), 16384u);
  EXPECT_EQ(mug.uvs.size(), mug.positions.size());
  EXPECT_EQ(mug.texture, nullptr);  // texture_map.png is absent from the data set
  EXPECT_NEAR(Size(mug).z(), 0.082f, 0.005f);
}

TEST(MeshLoaderTest, ObjWithTextureLoadsIt) {
  const TriMesh banana =
      LoadMeshFile(kData / "ycb-objects/pybullet_YcbBanana/textured_simple_reoriented.obj");
  ASSERT_NE(banana.texture, nullptr);
  EXPECT_EQ(banana.texture->width(), 4096);
  EXPECT_EQ(banana.uvs.size(), banana.positions.size());
  for (const auto& uv : banana.uvs) {
    ASSERT_GE(uv.y(), -0.01f);
    ASSERT_LE(uv.y(), 1.01f);
  }
}

TEST(MeshLoaderTest, PlyMeshesInMetresAndMillimetres) {
  const TriMesh aaa = LoadMeshFile(kStones / "low_res_AAA.ply");
  EXPECT_EQ(aaa.triangle_count(), 3740u);
  EXPECT_NEAR(Size(aaa).maxCoeff(), 0.20f, 0.01f);
  // Stored in millimetres: the caller scales.
  const TriMesh a0 =
      LoadMeshFile(kStones / "remeshed_high_res_A0.ply", Eigen::Vector3f::Constant(0.001f));
  EXPECT_NEAR(Size(a0).maxCoeff(), 0.444f, 0.005f);
  // Header lines end in a bare CR.
  const TriMesh cr = LoadMeshFile(kStones / "073ac15d-8ad2-4758-9c8c-5f8339b97edb_Mesh.ply");
  EXPECT_EQ(cr.triangle_count(), 26978u);
}

TEST(MeshLoaderTest, PointOnlyPlyAndMissingFileGiveClearErrors) {
  try {
    LoadMeshFile(kStones / "A46_point_cloud.ply");
    FAIL() << "a point cloud is not a mesh";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("A46_point_cloud.ply"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("no triangles"), std::string::npos) << e.what();
  }
  try {
    LoadMeshFile("/nonexistent/part.stl");
    FAIL() << "missing file";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/part.stl"), std::string::npos) << e.what();
  }
}

TEST(PackageResolverTest, ResolvesPackageFileAbsoluteAndRelative) {
  PackageResolver r;
  r.MapPackage("example-robot-data", kRobots);
  const std::string rel = "robots/panda_description/meshes/visual/link0.dae";
  EXPECT_EQ(r.Resolve("package://example-robot-data/" + rel, "/"),
            (kRobots / rel).lexically_normal());
  // A search path that holds the package folder, or is it.
  PackageResolver s;
  s.AddSearchPath(kRobots / "robots");
  EXPECT_TRUE(fs::exists(s.Resolve("package://panda_description/meshes/collision/link1.stl", "/")));
  PackageResolver t;
  t.AddSearchPath(kRobots / "robots/ur_description");
  EXPECT_TRUE(fs::exists(t.Resolve("package://ur_description/meshes/ur5/collision/base.stl", "/")));
  const fs::path abs = kRobots / rel;
  EXPECT_EQ(r.Resolve(abs.string(), "/elsewhere"), abs.lexically_normal());
  EXPECT_EQ(r.Resolve("file://" + abs.string(), "/elsewhere"), abs.lexically_normal());
  EXPECT_EQ(r.Resolve("visual/link0.dae", kRobots / "robots/panda_description/meshes"),
            abs.lexically_normal());
}

TEST(PackageResolverTest, UsesTandemPackagePathAndNamesWhereItLooked) {
  PackageResolver r;
  const std::string uri = "package://kinova_description/meshes/base.dae";
  try {
    r.Resolve(uri, "/");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(uri), std::string::npos) << e.what();
  }
  ::setenv("TANDEM_PACKAGE_PATH", ("/nonexistent:" + (kRobots / "robots").string()).c_str(), 1);
  EXPECT_TRUE(fs::exists(r.Resolve(uri, "/")));
  ::unsetenv("TANDEM_PACKAGE_PATH");
  try {
    r.Resolve("package://kinova_description/meshes/nope.dae", "/");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("nope.dae"), std::string::npos) << e.what();
  }
}

TEST(MeshCacheTest, LoadsEachFileAndScaleOnce) {
  MeshCache cache;
  const fs::path p = kRobots / "robots/panda_description/meshes/collision/link1.stl";
  const MeshPtr a = cache.Load(p);
  EXPECT_EQ(cache.Load(p), a);
  const MeshPtr half = cache.Load(p, Eigen::Vector3f::Constant(0.5f));
  EXPECT_NE(half, a);
  EXPECT_NEAR(half->Bounds().sizes().z(), 0.5f * a->Bounds().sizes().z(), 1e-6f);
}

}  // namespace
}  // namespace tandem::scene
