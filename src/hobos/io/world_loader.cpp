#include "hobos/io/world_loader.h"

#include <assimp/material.h>
#include <assimp/metadata.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <tinyxml2.h>

#include <assimp/Importer.hpp>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <tuple>
#include <utility>

#include "hobos/core/error.h"
#include "hobos/sim/mesh_shapes.h"

namespace hobos::io {
namespace fs = std::filesystem;
namespace {

using Matrix4d = Eigen::Matrix4d;

// y up to z up: a rotation of +90 degrees about x, (x, y, z) -> (x, -z, y).
Mat3d yUpToZUp() {
  Mat3d r;
  r << 1, 0, 0, 0, 0, -1, 0, 1, 0;
  return r;
}

Matrix4d toEigen(const aiMatrix4x4& m) {
  Matrix4d out;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) out(r, c) = double(m[r][c]);
  return out;
}

bool isCollada(const aiScene& scene) {
  aiString format;
  return scene.mMetaData && scene.mMetaData->Get("SourceAsset_Format", format) &&
         std::string(format.C_Str()).find("Collada") != std::string::npos;
}

std::string materialName(const aiScene& scene, const aiMesh& mesh, unsigned index) {
  if (mesh.mMaterialIndex < scene.mNumMaterials) {
    aiString name;
    if (scene.mMaterials[mesh.mMaterialIndex]->Get(AI_MATKEY_NAME, name) == AI_SUCCESS &&
        name.length > 0 && std::string(name.C_Str()) != AI_DEFAULT_MATERIAL_NAME)
      return name.C_Str();
  }
  if (mesh.mName.length > 0) return mesh.mName.C_Str();
  std::string fallback = "mesh";
  return fallback += std::to_string(index);
}

// Appends the triangles of every mesh under `node`, moved by T_out_node, to `out`.
void collectNode(const aiScene& scene, const aiNode& node, const Matrix4d& T_out_parent,
                 const Matrix4d& T_final, const std::string& stem,
                 std::map<std::string, std::uint32_t>& surfaces, sim::WorldMesh& out) {
  const Matrix4d T_out_node = T_out_parent * toEigen(node.mTransformation);
  const Matrix4d T = T_final * T_out_node;
  for (unsigned m = 0; m < node.mNumMeshes; ++m) {
    const aiMesh& mesh = *scene.mMeshes[node.mMeshes[m]];
    if (!(mesh.mPrimitiveTypes & aiPrimitiveType_TRIANGLE)) continue;
    const std::string surface = stem + "/" + materialName(scene, mesh, node.mMeshes[m]);
    const auto [it, added] = surfaces.emplace(surface, std::uint32_t(out.surface_names.size()));
    if (added) out.surface_names.push_back(surface);
    const auto offset = std::uint32_t(out.vertices.size());
    for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
      const aiVector3D& p = mesh.mVertices[v];
      const Eigen::Vector4d q = T * Eigen::Vector4d(p.x, p.y, p.z, 1.0);
      out.vertices.emplace_back(float(q.x()), float(q.y()), float(q.z()));
    }
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
      const aiFace& face = mesh.mFaces[f];
      if (face.mNumIndices != 3) continue;
      const unsigned* i = face.mIndices;
      if (i[0] == i[1] || i[1] == i[2] || i[0] == i[2]) continue;
      out.triangles.push_back({offset + i[0], offset + i[1], offset + i[2]});
      out.surface_ids.push_back(it->second);
    }
  }
  for (unsigned c = 0; c < node.mNumChildren; ++c)
    collectNode(scene, *node.mChildren[c], T_out_node, T_final, stem, surfaces, out);
}

// The file's text with the white space after each '>' that precedes a number removed:
// assimp 5.2 cannot parse COLLADA numbers with leading white space ("<color> 0.3 0.3 0.3 1"),
// which Gazebo and other readers accept (the AWS hospital meshes have them).
std::string withoutSpaceBeforeNumbers(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::string out;
  out.reserve(text.size());
  for (std::size_t i = 0; i < text.size(); ++i) {
    out.push_back(text[i]);
    if (text[i] != '>') continue;
    std::size_t j = i + 1;
    while (j < text.size() && std::isspace(static_cast<unsigned char>(text[j]))) ++j;
    if (j > i + 1 && j < text.size() && std::strchr("+-.0123456789", text[j])) i = j - 1;
  }
  return out;
}

// How a COLLADA file's <up_axis> is taken.
enum class ColladaUpAxis {
  kApply,   // the COLLADA standard (and loadMeshFile)
  kIgnore,  // as Gazebo does: the coordinates are z up whatever the file declares
};

// loadMeshFile with a per-axis scale (Gazebo's <scale>), applied in the z-up mesh frame.
sim::WorldMesh loadMeshScaled(const fs::path& path, const Vec3d& scale, bool y_up,
                              ColladaUpAxis collada_up_axis) {
  if (!fs::is_regular_file(path)) throw InputError(path.string() + ": mesh file not found");
  Assimp::Importer importer;
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE,
                              aiPrimitiveType_POINT | aiPrimitiveType_LINE);
  // With the up axis ignored assimp keeps the file's coordinates (it still applies the unit).
  importer.SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION,
                           collada_up_axis == ColladaUpAxis::kIgnore);
  constexpr unsigned kSteps = aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                              aiProcess_SortByPType | aiProcess_ValidateDataStructure;
  const aiScene* scene = importer.ReadFile(path.string(), kSteps);
  std::string error = scene ? "" : importer.GetErrorString();
  if (!scene && error.find("Cannot parse string") != std::string::npos) {
    std::string ext = path.extension().string();
    for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
    if (ext == ".dae") {
      const std::string text = withoutSpaceBeforeNumbers(path);
      scene = importer.ReadFileFromMemory(text.data(), text.size(), kSteps, "dae");
    }
  }
  if (!scene || !scene->mRootNode || (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE))
    throw InputError(path.string() + ": cannot read the mesh: " +
                     (error.empty() ? importer.GetErrorString() : error));
  Mat3d axes = Mat3d::Identity();
  if (isCollada(*scene)) {
    // assimp has applied the file's unit and, unless told not to, turned it to y up.
    if (collada_up_axis == ColladaUpAxis::kApply) axes = yUpToZUp();
  } else if (y_up) {
    axes = yUpToZUp();
  }
  Matrix4d T_final = Matrix4d::Identity();
  T_final.topLeftCorner<3, 3>() = scale.asDiagonal() * axes;
  sim::WorldMesh mesh;
  std::map<std::string, std::uint32_t> surfaces;
  collectNode(*scene, *scene->mRootNode, Matrix4d::Identity(), T_final, path.stem().string(),
              surfaces, mesh);
  if (mesh.triangles.empty()) throw InputError(path.string() + ": the mesh has no triangles");
  return mesh;
}

// ---- SDF -------------------------------------------------------------------------------

using tinyxml2::XMLElement;

// Reads Gazebo SDF files and collects their geometry into one mesh.
class SdfReader {
 public:
  SdfReader(const GazeboOptions& options, std::vector<fs::path> model_paths)
      : options_(options), model_paths_(std::move(model_paths)) {}

  // A model folder: its model.sdf (or the file model.config names), placed at T_world_model.
  void addModelFolder(const fs::path& folder, const Transform& T_world_model,
                      const std::string& name_override) {
    const fs::path sdf = modelSdf(folder);
    auto& document = open(sdf);
    const XMLElement* root = document.RootElement();
    const XMLElement* model = root ? root->FirstChildElement("model") : nullptr;
    if (!root || std::string(root->Name()) != "sdf" || !model)
      throw InputError(sdf.string() + ": not a Gazebo model (no <sdf><model>)");
    addModel(*model, T_world_model, "", sdf, folder, name_override);
  }

  // A world file: its <include>s and <model>s.
  std::string addWorld(const fs::path& file) {
    auto& document = open(file);
    const XMLElement* root = document.RootElement();
    const XMLElement* world = root ? root->FirstChildElement("world") : nullptr;
    if (!root || std::string(root->Name()) != "sdf" || !world)
      throw InputError(file.string() + ": not a Gazebo world (no <sdf><world>)");
    const Transform identity = Transform::Identity();
    for (const XMLElement* e = world->FirstChildElement(); e; e = e->NextSiblingElement()) {
      const std::string tag = e->Name();
      if (tag == "include") addInclude(*e, identity, "", file, file.parent_path());
      if (tag == "model") addModel(*e, identity, "", file, file.parent_path(), "");
    }
    const char* name = world->Attribute("name");
    return name ? name : file.stem().string();
  }

  sim::WorldMesh take() { return std::move(mesh_); }
  // Whether Gazebo's built-in ground plane was added (it is not in any model folder).
  [[nodiscard]] bool addedGroundPlane() const { return builtin_ground_planes_; }

 private:
  [[noreturn]] static void fail(const fs::path& file, const XMLElement& e,
                                const std::string& what) {
    throw InputError(file.string() + ":" + std::to_string(e.GetLineNum()) + ": " + what);
  }
  void skipOrFail(const fs::path& file, const XMLElement& e, const std::string& what) {
    if (!options_.skipped) fail(file, e, what);
    options_.skipped->push_back(file.string() + ":" + std::to_string(e.GetLineNum()) + ": " + what);
  }

  tinyxml2::XMLDocument& open(const fs::path& file) {
    auto& document = documents_[file];
    if (!document) {
      document = std::make_unique<tinyxml2::XMLDocument>();
      if (!fs::is_regular_file(file)) throw InputError(file.string() + ": file not found");
      if (document->LoadFile(file.string().c_str()) != tinyxml2::XML_SUCCESS)
        throw InputError(file.string() + ":" + std::to_string(document->ErrorLineNum()) +
                         ": malformed XML: " + document->ErrorStr());
    }
    return *document;
  }

  static fs::path modelSdf(const fs::path& folder) {
    // model.config names the SDF file per SDF version (<sdf version="1.5">model.sdf</sdf>):
    // take the newest that exists; model.sdf without one.
    const fs::path config = folder / "model.config";
    fs::path best = folder / "model.sdf";
    if (!fs::is_regular_file(config)) return best;
    tinyxml2::XMLDocument document;
    if (document.LoadFile(config.string().c_str()) != tinyxml2::XML_SUCCESS) return best;
    const XMLElement* root = document.RootElement();
    std::pair<int, int> best_version = {-1, -1};
    for (const XMLElement* sdf = root ? root->FirstChildElement("sdf") : nullptr; sdf;
         sdf = sdf->NextSiblingElement("sdf")) {
      if (!sdf->GetText()) continue;
      const fs::path named = folder / trim(sdf->GetText());
      std::pair<int, int> version = {0, 0};
      const char* text = sdf->Attribute("version");
      if (text) std::sscanf(text, "%d.%d", &version.first, &version.second);
      if (fs::is_regular_file(named) && version > best_version) {
        best = named;
        best_version = version;
      }
    }
    return best;
  }

  static std::string trim(const std::string& s) {
    const auto first = s.find_first_not_of(" \t\r\n");
    if (first == std::string::npos) return "";
    return s.substr(first, s.find_last_not_of(" \t\r\n") - first + 1);
  }

  static std::vector<double> numbers(const fs::path& file, const XMLElement& e, std::size_t count) {
    std::istringstream in(e.GetText() ? e.GetText() : "");
    std::vector<double> values;
    double v;
    while (in >> v) values.push_back(v);
    if (!in.eof() || values.size() != count)
      fail(file, e,
           std::string("<").append(e.Name()) + "> needs " + std::to_string(count) +
               " numbers, got '" + trim(e.GetText() ? e.GetText() : "") + "'");
    for (const double x : values)
      if (!std::isfinite(x)) fail(file, e, std::string("<").append(e.Name()) + "> is not finite");
    return values;
  }
  static double number(const fs::path& file, const XMLElement& parent, const char* tag) {
    const XMLElement* e = parent.FirstChildElement(tag);
    if (!e) fail(file, parent, std::string("<").append(parent.Name()) + "> lacks <" + tag + ">");
    return numbers(file, *e, 1)[0];
  }
  static Vec3d vector3(const fs::path& file, const XMLElement& e) {
    const auto v = numbers(file, e, 3);
    return Vec3d(v[0], v[1], v[2]);
  }

  // The element's <pose> child (identity without one): "x y z roll pitch yaw".
  static Transform pose(const fs::path& file, const XMLElement& element) {
    const XMLElement* e = element.FirstChildElement("pose");
    Transform T = Transform::Identity();
    if (!e) return T;
    const char* rotation = e->Attribute("rotation_format");
    if ((rotation && std::string(rotation) != "euler_rpy") || e->BoolAttribute("degrees"))
      fail(file, *e, "only <pose> in radians as roll pitch yaw is supported");
    for (const char* attribute : {"frame", "relative_to"}) {
      const char* frame = e->Attribute(attribute);
      if (frame && *frame)
        fail(file, *e,
             std::string("poses relative to another frame ('") + frame + "') are not supported");
    }
    const auto v = numbers(file, *e, 6);
    T.translation() = Vec3d(v[0], v[1], v[2]);
    T.linear() = (Eigen::AngleAxisd(v[5], Vec3d::UnitZ()) *
                  Eigen::AngleAxisd(v[4], Vec3d::UnitY()) * Eigen::AngleAxisd(v[3], Vec3d::UnitX()))
                     .toRotationMatrix();
    return T;
  }

  static std::string scoped(const std::string& scope, const XMLElement& e) {
    const char* name = e.Attribute("name");
    const std::string own = name && *name ? name : e.Name();
    return scope.empty() ? own : scope + "::" + own;
  }

  void addModel(const XMLElement& model, const Transform& T_parent, const std::string& scope,
                const fs::path& file, const fs::path& folder, const std::string& name_override) {
    const Transform T_parent_model = T_parent * pose(file, model);
    const std::string name = name_override.empty()
                                 ? scoped(scope, model)
                                 : (scope.empty() ? name_override : scope + "::" + name_override);
    const char* geometry_tag =
        options_.geometry == GazeboGeometry::kVisual ? "visual" : "collision";
    for (const XMLElement* e = model.FirstChildElement(); e; e = e->NextSiblingElement()) {
      const std::string tag = e->Name();
      if (tag == "link") {
        const Transform T_link = T_parent_model * pose(file, *e);
        const std::string link = scoped(name, *e);
        for (const XMLElement* g = e->FirstChildElement(geometry_tag); g;
             g = g->NextSiblingElement(geometry_tag))
          addGeometry(*g, T_link * pose(file, *g), scoped(link, *g), file, folder);
      } else if (tag == "model") {
        addModel(*e, T_parent_model, name, file, folder, "");
      } else if (tag == "include") {
        addInclude(*e, T_parent_model, name, file, folder);
      }
    }
  }

  void addInclude(const XMLElement& include, const Transform& T_parent, const std::string& scope,
                  const fs::path& file, const fs::path& folder) {
    const XMLElement* uri = include.FirstChildElement("uri");
    if (!uri || !uri->GetText()) fail(file, include, "<include> lacks <uri>");
    const std::string text = trim(uri->GetText());
    const auto model_folder = resolve(text, folder, /*want_folder=*/true);
    // Gazebo's own sun (a light) and ground plane (100 m x 100 m at z = 0), unless present.
    if (!model_folder && text == "model://sun") return;
    if (!model_folder && text == "model://ground_plane") {
      sim::WorldMesh plane =
          sim::quadMesh(Vec3d(-50, -50, 0), Vec3d(100, 0, 0), Vec3d(0, 100, 0), "ground_plane");
      mesh_.append(sim::transformed(plane, T_parent * pose(file, include)));
      builtin_ground_planes_ = true;
      return;
    }
    if (!model_folder) {
      skipOrFail(file, *uri, "cannot find the model '" + text + "'" + searchedIn(text, folder));
      return;
    }
    const XMLElement* name = include.FirstChildElement("name");
    const std::string name_text = name && name->GetText() ? trim(name->GetText()) : "";
    const fs::path sdf = modelSdf(*model_folder);
    auto& document = open(sdf);
    const XMLElement* root = document.RootElement();
    const XMLElement* model = root ? root->FirstChildElement("model") : nullptr;
    if (!root || !model) fail(file, include, sdf.string() + " is not a Gazebo model");
    addModel(*model, T_parent * pose(file, include), scope, sdf, *model_folder, name_text);
  }

  void addGeometry(const XMLElement& element, const Transform& T_world_element,
                   const std::string& name, const fs::path& file, const fs::path& folder) {
    const XMLElement* geometry = element.FirstChildElement("geometry");
    if (!geometry)
      fail(file, element, std::string("<").append(element.Name()) + "> lacks <geometry>");
    const XMLElement* shape = geometry->FirstChildElement();
    if (!shape) return;  // no shape: nothing to add
    const std::string type = shape->Name();
    sim::WorldMesh part;
    if (type == "mesh") {
      const XMLElement* uri = shape->FirstChildElement("uri");
      if (!uri || !uri->GetText()) fail(file, *shape, "<mesh> lacks <uri>");
      if (shape->FirstChildElement("submesh")) {
        skipOrFail(file, *shape, "<submesh> is not supported");
        return;
      }
      const std::string text = trim(uri->GetText());
      const auto path = resolve(text, folder, /*want_folder=*/false);
      if (!path) {
        skipOrFail(file, *uri, "cannot find the mesh '" + text + "'" + searchedIn(text, folder));
        return;
      }
      const XMLElement* scale_element = shape->FirstChildElement("scale");
      const Vec3d scale = scale_element ? vector3(file, *scale_element) : Vec3d::Ones();
      part = cachedMesh(*path, scale, file, *uri);
      for (std::string& surface : part.surface_names) {
        const auto slash = surface.find('/');
        surface = name + surface.substr(slash == std::string::npos ? surface.size() : slash);
      }
    } else if (type == "box") {
      const XMLElement* size = shape->FirstChildElement("size");
      if (!size) fail(file, *shape, "<box> lacks <size>");
      const Vec3d half = 0.5 * vector3(file, *size);
      if ((half.array() < 0.0).any()) fail(file, *size, "<size> must not be negative");
      part = sim::boxMesh(-half, half, name);
    } else if (type == "cylinder") {
      const double radius = number(file, *shape, "radius");
      const double length = number(file, *shape, "length");
      if (!(radius > 0.0) || !(length > 0.0))
        fail(file, *shape, "<cylinder> needs a positive <radius> and <length>");
      part = sim::cylinderMesh(Vec3d(0, 0, -length / 2), radius, length, name);
    } else if (type == "plane") {
      const XMLElement* normal_element = shape->FirstChildElement("normal");
      const XMLElement* size_element = shape->FirstChildElement("size");
      const Vec3d normal =
          normal_element ? vector3(file, *normal_element).normalized() : Vec3d::UnitZ();
      Eigen::Vector2d size(1.0, 1.0);
      if (size_element) {
        const auto v = numbers(file, *size_element, 2);
        size = Eigen::Vector2d(v[0], v[1]);
      }
      if (!normal.allFinite() || !(size.array() > 0.0).all())
        fail(file, *shape, "<plane> needs a non-zero <normal> and a positive <size>");
      const Mat3d R = Eigen::Quaterniond::FromTwoVectors(Vec3d::UnitZ(), normal).toRotationMatrix();
      const Vec3d u = R * Vec3d(size.x(), 0, 0), v = R * Vec3d(0, size.y(), 0);
      part = sim::quadMesh(-0.5 * (u + v), u, v, name);
    } else if (type == "empty") {
      return;
    } else {
      skipOrFail(file, *shape, "geometry <" + type + "> is not supported");
      return;
    }
    mesh_.append(sim::transformed(part, T_world_element));
  }

  sim::WorldMesh cachedMesh(const fs::path& path, const Vec3d& scale, const fs::path& file,
                            const XMLElement& uri) {
    const auto key = std::make_tuple(path.string(), scale.x(), scale.y(), scale.z());
    auto it = meshes_.find(key);
    if (it == meshes_.end()) {
      try {
        it = meshes_
                 .emplace(key,
                          loadMeshScaled(path, scale, false,
                                         options_.apply_collada_up_axis ? ColladaUpAxis::kApply
                                                                        : ColladaUpAxis::kIgnore))
                 .first;
      } catch (const InputError& error) {
        fail(file, uri, error.what());
      }
    }
    return it->second;
  }

  // A URI as a file or folder: model://NAME/rest, file://path, or a path relative to `folder`.
  std::optional<fs::path> resolve(const std::string& uri, const fs::path& folder,
                                  bool want_folder) const {
    auto exists = [&](const fs::path& p) {
      return want_folder ? fs::is_directory(p) : fs::is_regular_file(p);
    };
    for (const fs::path& candidate : candidates(uri, folder))
      if (exists(candidate)) return candidate;
    return std::nullopt;
  }
  std::vector<fs::path> candidates(const std::string& uri, const fs::path& folder) const {
    const std::string model_scheme = "model://", file_scheme = "file://";
    if (uri.rfind(model_scheme, 0) == 0) {
      const std::string rest = uri.substr(model_scheme.size());
      const auto slash = rest.find('/');
      const std::string name = rest.substr(0, slash);
      const fs::path tail =
          slash == std::string::npos ? fs::path() : fs::path(rest.substr(slash + 1));
      std::vector<fs::path> out;
      if (folder.filename() == name) out.push_back(folder / tail);
      out.push_back(folder.parent_path() / name / tail);
      for (const fs::path& root : model_paths_) out.push_back(root / name / tail);
      for (fs::path& p : out) p = p.lexically_normal();
      return out;
    }
    // file:// and plain paths: absolute, or relative to the file's folder or (as Gazebo
    // resolves them against its working and resource folders) to one of its ancestors.
    std::string text = uri;
    if (uri.rfind(file_scheme, 0) == 0)
      text = uri.substr(file_scheme.size());
    else if (uri.find("://") != std::string::npos)
      return {};  // http://, package://: not here
    const fs::path p = text;
    if (p.is_absolute()) return {p};
    std::vector<fs::path> out;
    for (fs::path dir = folder; !dir.empty(); dir = dir.parent_path()) {
      out.push_back((dir / p).lexically_normal());
      if (dir == dir.parent_path()) break;
    }
    return out;
  }
  std::string searchedIn(const std::string& uri, const fs::path& folder) const {
    const auto list = candidates(uri, folder);
    if (list.empty()) return " (only model://, file:// and paths are supported)";
    std::string out = " (looked for";
    for (std::size_t i = 0; i < list.size(); ++i) out += (i ? ", " : " ") + list[i].string();
    return out + ")";
  }

  const GazeboOptions& options_;
  std::vector<fs::path> model_paths_;
  std::map<fs::path, std::unique_ptr<tinyxml2::XMLDocument>> documents_;
  std::map<std::tuple<std::string, double, double, double>, sim::WorldMesh> meshes_;
  sim::WorldMesh mesh_;
  bool builtin_ground_planes_ = false;
};

}  // namespace

sim::WorldMesh loadMeshFile(const fs::path& path, double scale, bool y_up) {
  return loadMeshScaled(path, Vec3d::Constant(scale), y_up, ColladaUpAxis::kApply);
}

sim::WorldMesh loadGazeboModel(const fs::path& folder, const GazeboOptions& options) {
  if (!fs::is_directory(folder)) throw InputError(folder.string() + ": not a model folder");
  const fs::path normal = fs::absolute(folder).lexically_normal();
  const fs::path model_folder = normal.has_filename() ? normal : normal.parent_path();
  SdfReader reader(options, options.model_paths);
  reader.addModelFolder(model_folder, Transform::Identity(), "");
  sim::WorldMesh mesh = reader.take();
  if (mesh.triangles.empty())
    throw InputError((model_folder / "model.sdf").string() + ": the model has no geometry");
  return mesh;
}

sim::World loadGazeboWorld(const fs::path& world_file, const GazeboOptions& options) {
  const fs::path file = fs::absolute(world_file).lexically_normal();
  const fs::path folder = file.parent_path();
  // model://NAME resolves against these folders (as Gazebo's model path would).
  std::vector<fs::path> model_paths = {folder, folder / "models", folder.parent_path() / "models"};
  model_paths.insert(model_paths.end(), options.model_paths.begin(), options.model_paths.end());
  SdfReader reader(options, model_paths);
  sim::World world;
  world.name = reader.addWorld(file);
  const bool ground_plane = reader.addedGroundPlane();
  world.mesh = reader.take();
  if (world.mesh.triangles.empty()) throw InputError(file.string() + ": the world has no geometry");
  // The bounds of everything but a built-in ground plane (which would make it 100 m wide).
  for (std::size_t t = 0; t < world.mesh.triangles.size(); ++t) {
    if (ground_plane && world.mesh.surface_names[world.mesh.surface_ids[t]] == "ground_plane")
      continue;
    for (const std::uint32_t v : world.mesh.triangles[t])
      world.explore_box.extend(world.mesh.vertices[v].cast<double>());
  }
  if (world.explore_box.empty()) world.explore_box = world.mesh.bounds();
  return world;
}

}  // namespace hobos::io
