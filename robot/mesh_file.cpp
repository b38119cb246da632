#include "robot/mesh_file.hpp"

#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <assimp/Importer.hpp>

#include "robot/input_error.hpp"

namespace crossbench::robot {

TriangleMesh load_mesh_file(const std::filesystem::path& file, const Eigen::Vector3d& scale) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) {
    throw InputError(InputProblem{file.string(), 0, 0, "", "mesh file not found"});
  }
  Assimp::Importer importer;
  importer.SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, true);
  const aiScene* scene =
      importer.ReadFile(file.string(), aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                                           aiProcess_PreTransformVertices | aiProcess_SortByPType);
  if (scene == nullptr) {
    throw InputError(InputProblem{file.string(), 0, 0, "",
                                  std::string("cannot read mesh: ") + importer.GetErrorString()});
  }
  TriangleMesh mesh;
  const Eigen::Vector3f s = scale.cast<float>();
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* in = scene->mMeshes[m];
    const int offset = static_cast<int>(mesh.vertices.size());
    for (unsigned v = 0; v < in->mNumVertices; ++v) {
      const aiVector3D& p = in->mVertices[v];
      mesh.vertices.emplace_back(p.x * s.x(), p.y * s.y(), p.z * s.z());
    }
    for (unsigned f = 0; f < in->mNumFaces; ++f) {
      const aiFace& face = in->mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines carry no surface
      mesh.triangles.emplace_back(offset + static_cast<int>(face.mIndices[0]),
                                  offset + static_cast<int>(face.mIndices[1]),
                                  offset + static_cast<int>(face.mIndices[2]));
    }
  }
  if (mesh.triangles.empty()) {
    throw InputError(InputProblem{file.string(), 0, 0, "", "mesh holds no triangles"});
  }
  for (const auto& v : mesh.vertices) {
    if (!v.allFinite()) {
      throw InputError(InputProblem{file.string(), 0, 0, "", "mesh has non-finite vertices"});
    }
  }
  return mesh;
}

}  // namespace crossbench::robot
