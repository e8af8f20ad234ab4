#include "core/model/mesh_file.hpp"

#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <assimp/Importer.hpp>

#include "core/errors.hpp"

namespace seedumi::model {
namespace {

// Nodes carry their own transforms (not in STL, but in formats like .dae), so
// meshes are collected through the node tree.
void collect(const aiScene& scene, const aiNode& node, const aiMatrix4x4& parent, const Vec3& scale,
             TriangleMesh& out) {
  const aiMatrix4x4 world = parent * node.mTransformation;
  aiMatrix3x3 normal_matrix(world);
  normal_matrix.Inverse().Transpose();
  for (unsigned m = 0; m < node.mNumMeshes; ++m) {
    const aiMesh& mesh = *scene.mMeshes[node.mMeshes[m]];
    if (!(mesh.mPrimitiveTypes & aiPrimitiveType_TRIANGLE)) continue;
    const auto base = static_cast<std::uint32_t>(out.vertex_count());
    for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
      const aiVector3D p = world * mesh.mVertices[v];
      aiVector3D n = mesh.HasNormals() ? normal_matrix * mesh.mNormals[v] : aiVector3D(0, 0, 1);
      n.Normalize();
      out.positions.insert(out.positions.end(),
                           {static_cast<float>(p.x * scale[0]), static_cast<float>(p.y * scale[1]),
                            static_cast<float>(p.z * scale[2])});
      out.normals.insert(out.normals.end(), {n.x, n.y, n.z});
    }
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
      const aiFace& face = mesh.mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines left by the triangulation
      for (unsigned k = 0; k < 3; ++k) out.indices.push_back(base + face.mIndices[k]);
    }
  }
  for (unsigned c = 0; c < node.mNumChildren; ++c)
    collect(scene, *node.mChildren[c], world, scale, out);
}

}  // namespace

TriangleMesh load_mesh_file(const std::filesystem::path& file, const Vec3& scale) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) {
    throw IoError("mesh file " + file.string() + " does not exist");
  }
  Assimp::Importer importer;
  // Flat normals: the exoskeleton shells are faceted parts, and STL carries no
  // smoothing information anyway.
  const aiScene* scene = importer.ReadFile(
      file.string(), aiProcess_Triangulate | aiProcess_GenNormals | aiProcess_SortByPType);
  if (scene == nullptr || scene->mRootNode == nullptr ||
      (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE) != 0) {
    throw FormatError("cannot read mesh " + file.string() + ": " + importer.GetErrorString());
  }
  TriangleMesh out;
  collect(*scene, *scene->mRootNode, aiMatrix4x4(), scale, out);
  if (out.empty()) throw FormatError("mesh " + file.string() + " holds no triangles");
  return out;
}

}  // namespace seedumi::model
