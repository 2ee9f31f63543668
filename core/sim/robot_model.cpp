#include "core/sim/robot_model.h"

#include <cmath>
#include <filesystem>
#include <functional>
#include <limits>
#include <map>

#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>
#include <assimp/Importer.hpp>

#include "core/util/atomic_file.h"
#include "core/util/error.h"
#include "core/util/log.h"

namespace ink {
namespace fs = std::filesystem;
namespace {

Eigen::Isometry3d to_iso(const urdf::Pose& p) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z)
                   .normalized()
                   .toRotationMatrix();
  T.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  return T;
}

std::string resolve_mesh(const std::string& uri, const fs::path& urdf_dir) {
  std::string rel = uri;
  if (rel.rfind("file://", 0) == 0) return rel.substr(7);
  if (rel.rfind("package://", 0) == 0) {
    rel = rel.substr(10);
    // package://name/rest: look for name/rest and rest in the URDF folder and its parents.
    const std::string rest =
        rel.find('/') == std::string::npos ? rel : rel.substr(rel.find('/') + 1);
    for (fs::path d = urdf_dir; !d.empty(); d = d.parent_path()) {
      for (const std::string& cand : {rel, rest})
        if (fs::exists(d / cand)) return (d / cand).string();
      if (d == d.parent_path()) break;
    }
    return (urdf_dir / rest).string();
  }
  const fs::path p(rel);
  return p.is_absolute() ? rel : (urdf_dir / p).string();
}

/// Triangles of a mesh file, scaled, as one point list (3 per triangle).
std::vector<Eigen::Vector3d> load_mesh(const std::string& file, const Eigen::Vector3d& scale,
                                       const std::string& urdf, const std::string& field) {
  Assimp::Importer imp;
  const aiScene* sc = imp.ReadFile(file, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                                             aiProcess_PreTransformVertices);
  if (!sc || !sc->mRootNode || sc->mNumMeshes == 0)
    throw Error(urdf, field, "cannot load mesh \"" + file + "\": " + imp.GetErrorString());
  std::vector<Eigen::Vector3d> tris;
  for (unsigned m = 0; m < sc->mNumMeshes; ++m) {
    const aiMesh* mesh = sc->mMeshes[m];
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      const aiFace& face = mesh->mFaces[f];
      if (face.mNumIndices != 3) continue;
      for (int k = 0; k < 3; ++k) {
        const aiVector3D& v = mesh->mVertices[face.mIndices[k]];
        tris.emplace_back(v.x * scale.x(), v.y * scale.y(), v.z * scale.z());
      }
    }
  }
  if (tris.empty()) throw Error(urdf, field, "mesh \"" + file + "\" has no triangles");
  return tris;
}

/// Triangles of a URDF geometry (mesh, box, cylinder, sphere) in the geometry's frame.
std::vector<Eigen::Vector3d> geometry_triangles(const urdf::Geometry& g, const fs::path& dir,
                                                const std::string& urdf, const std::string& field) {
  std::vector<Eigen::Vector3d> t;
  auto quad = [&t](const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                   const Eigen::Vector3d& d) {
    t.insert(t.end(), {a, b, c, a, c, d});
  };
  switch (g.type) {
    case urdf::Geometry::MESH: {
      const auto& m = static_cast<const urdf::Mesh&>(g);
      return load_mesh(resolve_mesh(m.filename, dir), {m.scale.x, m.scale.y, m.scale.z}, urdf,
                       field);
    }
    case urdf::Geometry::BOX: {
      const auto& b = static_cast<const urdf::Box&>(g);
      const Eigen::Vector3d h(b.dim.x / 2, b.dim.y / 2, b.dim.z / 2);
      auto P = [&h](int x, int y, int z) {
        return Eigen::Vector3d(x * h.x(), y * h.y(), z * h.z());
      };
      quad(P(-1, -1, -1), P(-1, 1, -1), P(1, 1, -1), P(1, -1, -1));
      quad(P(-1, -1, 1), P(1, -1, 1), P(1, 1, 1), P(-1, 1, 1));
      quad(P(-1, -1, -1), P(1, -1, -1), P(1, -1, 1), P(-1, -1, 1));
      quad(P(-1, 1, -1), P(-1, 1, 1), P(1, 1, 1), P(1, 1, -1));
      quad(P(-1, -1, -1), P(-1, -1, 1), P(-1, 1, 1), P(-1, 1, -1));
      quad(P(1, -1, -1), P(1, 1, -1), P(1, 1, 1), P(1, -1, 1));
      return t;
    }
    case urdf::Geometry::CYLINDER: {
      const auto& c = static_cast<const urdf::Cylinder&>(g);
      const int n = 16;
      const double r = c.radius, hz = c.length / 2;
      for (int k = 0; k < n; ++k) {
        const double a0 = 2 * M_PI * k / n, a1 = 2 * M_PI * (k + 1) / n;
        const Eigen::Vector3d p0(r * std::cos(a0), r * std::sin(a0), 0),
            p1(r * std::cos(a1), r * std::sin(a1), 0);
        const Eigen::Vector3d up(0, 0, hz);
        quad(p0 - up, p1 - up, p1 + up, p0 + up);
        t.insert(t.end(), {-up, p1 - up, p0 - up, up, p0 + up, p1 + up});
      }
      return t;
    }
    case urdf::Geometry::SPHERE: {
      const auto& s = static_cast<const urdf::Sphere&>(g);
      const int n = 12, m = 8;
      auto P = [&](int i, int j) {
        const double th = M_PI * j / m, ph = 2 * M_PI * i / n;
        return Eigen::Vector3d(s.radius * std::sin(th) * std::cos(ph),
                               s.radius * std::sin(th) * std::sin(ph), s.radius * std::cos(th));
      };
      for (int j = 0; j < m; ++j)
        for (int i = 0; i < n; ++i) quad(P(i, j), P(i, j + 1), P(i + 1, j + 1), P(i + 1, j));
      return t;
    }
  }
  throw Error(urdf, field, "unsupported geometry type");
}

}  // namespace

RobotModel RobotModel::load(const std::string& path) {
  const std::string xml = read_file(path, 16u << 20);
  console_bridge::setLogLevel(console_bridge::CONSOLE_BRIDGE_LOG_NONE);  // library never prints
  urdf::ModelInterfaceSharedPtr u;
  try {
    u = urdf::parseURDF(xml);
  } catch (const std::exception& e) {
    throw Error(path, "robot", std::string("invalid URDF: ") + e.what());
  }
  if (!u || !u->getRoot()) throw Error(path, "robot", "invalid URDF (urdfdom could not parse it)");
  RobotModel model;
  model.name_ = u->getName();
  model.path_ = path;
  const fs::path dir = fs::path(path).parent_path();
  std::map<std::string, int> link_ids;

  // Depth-first from the root so parents come before children.
  std::function<void(const urdf::LinkConstSharedPtr&, int)> visit =
      [&](const urdf::LinkConstSharedPtr& l, int parent_joint) {
        RobotLink link;
        link.name = l->name;
        link.parent_joint = parent_joint;
        const std::string field = "link[" + l->name + "]";
        if (l->inertial) {
          link.mass = l->inertial->mass;
          if (!(link.mass >= 0)) throw Error(path, field + ".inertial.mass", "must be >= 0");
          link.com = to_iso(l->inertial->origin).translation();
          Eigen::Matrix3d I;
          I << l->inertial->ixx, l->inertial->ixy, l->inertial->ixz, l->inertial->ixy,
              l->inertial->iyy, l->inertial->iyz, l->inertial->ixz, l->inertial->iyz,
              l->inertial->izz;
          I = to_iso(l->inertial->origin).linear() * I *
              to_iso(l->inertial->origin).linear().transpose();
          link.inertia_diagonal =
              Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(I).eigenvalues().cwiseMax(1e-9);
        }
        for (std::size_t k = 0; k < l->visual_array.size(); ++k) {
          const auto& v = l->visual_array[k];
          if (!v || !v->geometry) continue;
          Color c{150, 150, 155};
          urdf::MaterialSharedPtr mat = v->material;
          if (mat && mat->color.a == 0 && u->getMaterial(mat->name))
            mat = u->getMaterial(mat->name);
          if (mat) {
            auto ch = [](float x) {
              return static_cast<std::uint8_t>(std::lround(std::clamp(x, 0.0f, 1.0f) * 255));
            };
            c = {ch(mat->color.r), ch(mat->color.g), ch(mat->color.b)};
          }
          const auto tris = geometry_triangles(*v->geometry, dir, path,
                                               field + ".visual[" + std::to_string(k) + "]");
          const Eigen::Isometry3d T = to_iso(v->origin);
          for (std::size_t i = 0; i + 2 < tris.size(); i += 3)
            link.visual.add_triangle((T * tris[i]).cast<float>(), (T * tris[i + 1]).cast<float>(),
                                     (T * tris[i + 2]).cast<float>(), c);
        }
        for (std::size_t k = 0; k < l->collision_array.size(); ++k) {
          const auto& col = l->collision_array[k];
          if (!col || !col->geometry) continue;
          const auto tris = geometry_triangles(*col->geometry, dir, path,
                                               field + ".collision[" + std::to_string(k) + "]");
          const Eigen::Isometry3d T = to_iso(col->origin);
          std::vector<Eigen::Vector3d> hull;
          hull.reserve(tris.size());
          for (const auto& p : tris) hull.push_back(T * p);
          link.collision_hulls.push_back(std::move(hull));
        }
        const int id = static_cast<int>(model.links_.size());
        link_ids[l->name] = id;
        model.links_.push_back(std::move(link));
        for (const auto& cl : l->child_links) {
          const urdf::JointConstSharedPtr& uj = cl->parent_joint;
          RobotJoint j;
          j.name = uj->name;
          j.parent = id;
          j.origin = to_iso(uj->parent_to_joint_origin_transform);
          j.axis = Eigen::Vector3d(uj->axis.x, uj->axis.y, uj->axis.z);
          const std::string jf = "joint[" + uj->name + "]";
          switch (uj->type) {
            case urdf::Joint::FIXED:
              j.type = RobotJoint::Type::Fixed;
              break;
            case urdf::Joint::REVOLUTE:
              j.type = RobotJoint::Type::Revolute;
              break;
            case urdf::Joint::CONTINUOUS:
              j.type = RobotJoint::Type::Continuous;
              break;
            case urdf::Joint::PRISMATIC:
              j.type = RobotJoint::Type::Prismatic;
              break;
            default:
              throw Error(path, jf + ".type",
                          "only fixed, revolute, continuous and prismatic joints");
          }
          if (j.movable()) {
            if (j.axis.norm() < 1e-9) throw Error(path, jf + ".axis", "zero axis");
            j.axis.normalize();
          }
          if (uj->limits) {
            j.lower = uj->limits->lower;
            j.upper = uj->limits->upper;
            j.velocity = uj->limits->velocity;
            j.effort = uj->limits->effort;
          }
          if (j.type == RobotJoint::Type::Continuous) {
            j.lower = -std::numeric_limits<double>::infinity();
            j.upper = std::numeric_limits<double>::infinity();
          } else if (j.movable() && !(j.lower <= j.upper)) {
            throw Error(path, jf + ".limit", "lower > upper");
          }
          const int jid = static_cast<int>(model.joints_.size());
          model.joints_.push_back(j);
          model.links_[id].child_joints.push_back(jid);
          visit(cl, jid);
          model.joints_[jid].child = link_ids[cl->name];
        }
      };
  visit(u->getRoot(), -1);
  log(LogLevel::Debug,
      "robot " + model.name_ + ": " + std::to_string(model.links_.size()) + " links");
  return model;
}

int RobotModel::link_index(const std::string& n) const {
  for (std::size_t i = 0; i < links_.size(); ++i)
    if (links_[i].name == n) return static_cast<int>(i);
  return -1;
}

int RobotModel::joint_index(const std::string& n) const {
  for (std::size_t i = 0; i < joints_.size(); ++i)
    if (joints_[i].name == n) return static_cast<int>(i);
  return -1;
}

std::vector<int> RobotModel::chain(const std::string& from, const std::string& to) const {
  const int a = link_index(from), b = link_index(to);
  if (a < 0) throw Error(path_, "link[" + from + "]", "no such link");
  if (b < 0) throw Error(path_, "link[" + to + "]", "no such link");
  std::vector<int> rev;
  for (int l = b; l != a; l = joints_[links_[l].parent_joint].parent) {
    if (links_[l].parent_joint < 0)
      throw Error(path_, "link[" + to + "]", "does not descend from " + from);
    rev.push_back(links_[l].parent_joint);
  }
  return {rev.rbegin(), rev.rend()};
}

std::vector<Eigen::Isometry3d> RobotModel::link_poses(const std::vector<double>& q) const {
  std::vector<Eigen::Isometry3d> T(links_.size(), Eigen::Isometry3d::Identity());
  for (std::size_t l = 1; l < links_.size(); ++l) {  // parents precede children
    const RobotJoint& j = joints_[links_[l].parent_joint];
    const double v =
        links_[l].parent_joint < static_cast<int>(q.size()) ? q[links_[l].parent_joint] : 0.0;
    Eigen::Isometry3d M = Eigen::Isometry3d::Identity();
    if (j.type == RobotJoint::Type::Revolute || j.type == RobotJoint::Type::Continuous)
      M.linear() = Eigen::AngleAxisd(v, j.axis).toRotationMatrix();
    else if (j.type == RobotJoint::Type::Prismatic)
      M.translation() = v * j.axis;
    T[l] = T[j.parent] * j.origin * M;
  }
  return T;
}

}  // namespace ink
