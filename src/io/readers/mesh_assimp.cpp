// The mesh formats of loadTriangleMesh other than PLY (mesh_io.h) through assimp, in the
// readers module (readers_module.h says why assimp is kept out of the binary).
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <assimp/Importer.hpp>

#include "fieldray/util/error.h"
#include "readers_impl.h"

namespace fieldray::readers {

TriangleMesh readAssimpMesh(const std::string& file, const std::string& jsonPath) {
  Assimp::Importer importer;  // owns the imported scene (RAII)
  const aiScene* scene = importer.ReadFile(
      // ValidateDataStructure runs first: without it a face index past the vertices is read
      // out of bounds by the later steps (found by fuzzing).
      file, aiProcess_ValidateDataStructure | aiProcess_Triangulate |
                aiProcess_PreTransformVertices | aiProcess_SortByPType);
  if (!scene || (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE))
    throw InputError(file, jsonPath, std::string("cannot read mesh: ") + importer.GetErrorString());
  TriangleMesh mesh;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* in = scene->mMeshes[m];
    if (!(in->mPrimitiveTypes & aiPrimitiveType_TRIANGLE))
      continue;  // points and lines bound nothing
    const auto base = std::uint32_t(mesh.vertices.size());
    for (unsigned v = 0; v < in->mNumVertices; ++v)
      mesh.vertices.emplace_back(in->mVertices[v].x, in->mVertices[v].y, in->mVertices[v].z);
    for (unsigned f = 0; f < in->mNumFaces; ++f) {
      const aiFace& face = in->mFaces[f];
      if (face.mNumIndices != 3) continue;
      mesh.triangles.push_back(
          {base + face.mIndices[0], base + face.mIndices[1], base + face.mIndices[2]});
    }
  }
  if (mesh.triangles.empty()) throw InputError(file, jsonPath, "mesh has no triangles");
  return mesh;
}

}  // namespace fieldray::readers
