#pragma once
// Link meshes from disk (assimp): every mesh of the file, triangulated, with
// per-vertex normals, as one plain TriangleMesh.
#include <filesystem>

#include "core/model/geometry.hpp"

namespace seedumi::model {

// `scale` multiplies each coordinate (URDF <mesh scale="...">).
// IoError naming the file when it does not exist; FormatError naming the file
// and assimp's reason when it cannot be read or holds no triangles.
TriangleMesh load_mesh_file(const std::filesystem::path& file, const Vec3& scale = {1, 1, 1});

}  // namespace seedumi::model
