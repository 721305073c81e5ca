#include "scene/robot_model.h"

#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <sstream>
#include <stdexcept>

#include "common/image_io.h"
#include "scene/internal_console_capture.h"
#include "scene/internal_urdf_check.h"

namespace tandem::scene {
namespace fs = std::filesystem;

namespace {

Eigen::Isometry3d ToIsometry(const urdf::Pose& p) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  X.linear() = Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z)
                   .normalized()
                   .toRotationMatrix();
  return X;
}

JointType ToJointType(int t) {
  switch (t) {
    case urdf::Joint::REVOLUTE:
      return JointType::kRevolute;
    case urdf::Joint::CONTINUOUS:
      return JointType::kContinuous;
    case urdf::Joint::PRISMATIC:
      return JointType::kPrismatic;
    case urdf::Joint::FLOATING:
      return JointType::kFloating;
    case urdf::Joint::PLANAR:
      return JointType::kPlanar;
    default:
      return JointType::kFixed;
  }
}

bool IsMovable(JointType t) {
  return t == JointType::kRevolute || t == JointType::kContinuous || t == JointType::kPrismatic;
}

std::string Join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) {
    s += (s.empty() ? "" : "; ") + x;
  }
  return s;
}

}  // namespace

namespace {

/** Parses with urdfdom, turning its console messages into an exception or warnings. */
urdf::ModelInterfaceSharedPtr ParseWithUrdfdom(const std::string& xml, const std::string& what,
                                               std::vector<std::string>& warnings) {
  internal::ConsoleCapture capture;
  urdf::ModelInterfaceSharedPtr model;
  try {
    model = urdf::parseURDF(xml);
  } catch (const std::exception& e) {
    throw std::runtime_error(what + ": urdfdom: " + std::string(e.what()));
  }
  const std::string prefix = what + ": urdfdom: ";
  for (const auto& w : capture.warnings()) {
    warnings.push_back(prefix + w);
  }
  if (!model) {
    throw std::runtime_error(
        what + ": urdfdom rejected it: " +
        (capture.errors().empty() ? "no reason given" : Join(capture.errors())));
  }
  return model;
}

}  // namespace

/** Turns a parsed urdf::ModelInterface into a RobotModel: order, indices, geometry. */
class internal_RobotBuilder {
 public:
  internal_RobotBuilder(const std::string& what, const fs::path& base_dir,
                        const RobotLoadOptions& options, MeshCache& cache)
      : what_(what), base_dir_(base_dir), options_(options), cache_(cache) {}

  RobotModel Build(const urdf::ModelInterface& m, const internal::UrdfOutline& outline) {
    model_.name_ = m.getName();
    Visit(m, outline, AddLink(*m.getRoot(), -1));
    ResolveMimics(m);
    AssignPositions();
    return std::move(model_);
  }

  /** Parses, checks and builds; the one entry point of both RobotModel loaders. */
  static RobotModel Load(const std::string& xml, const fs::path& base_dir, const std::string& what,
                         const RobotLoadOptions& options, MeshCache* cache);

 private:
  /** Depth-first from the root (parents first), children in document order, so an arm's
   * joints come out shoulder to wrist and each chain's q indices are consecutive. */
  void Visit(const urdf::ModelInterface& m, const internal::UrdfOutline& outline, int link) {
    std::vector<urdf::JointSharedPtr> kids = m.getLink(model_.links_[link].name)->child_joints;
    std::sort(kids.begin(), kids.end(), [&](const auto& a, const auto& b) {
      return DocIndex(outline, a->name) < DocIndex(outline, b->name);
    });
    for (const auto& j : kids) {
      Visit(m, outline, AddJoint(*j, link, m));
    }
  }

  static size_t DocIndex(const internal::UrdfOutline& o, const std::string& joint) {
    return static_cast<size_t>(std::find(o.joints.begin(), o.joints.end(), joint) -
                               o.joints.begin());
  }

  void Warn(const std::string& msg) { model_.warnings_.push_back(what_ + ": " + msg); }

  /** Adds the joint and its child link; returns the child link's index. */
  int AddJoint(const urdf::Joint& uj, int parent_link, const urdf::ModelInterface& m) {
    Joint j;
    j.name = uj.name;
    j.type = ToJointType(uj.type);
    j.parent_link = parent_link;
    j.X_PJ = ToIsometry(uj.parent_to_joint_origin_transform);
    Eigen::Vector3d axis(uj.axis.x, uj.axis.y, uj.axis.z);
    if (IsMovable(j.type) && axis.norm() < 1e-12) {
      throw std::runtime_error(what_ + ": joint '" + j.name + "': axis is zero");
    }
    j.axis_J = axis.norm() > 1e-12 ? axis.normalized() : Eigen::Vector3d::UnitZ();
    if (uj.limits) {
      j.velocity_limit = uj.limits->velocity;
      j.effort_limit = uj.limits->effort;
      if (j.type == JointType::kRevolute || j.type == JointType::kPrismatic) {
        j.lower = uj.limits->lower;
        j.upper = uj.limits->upper;
      }
    }
    if (j.lower > j.upper) {
      Warn("joint '" + j.name + "': lower limit " + std::to_string(j.lower) + " > upper " +
           std::to_string(j.upper) + "; swapped");
      std::swap(j.lower, j.upper);
    }
    if (j.type == JointType::kFloating || j.type == JointType::kPlanar) {
      Warn("joint '" + j.name + "': " + (j.type == JointType::kFloating ? "floating" : "planar") +
           " joints are not supported; held fixed at zero");
    }
    const int index = static_cast<int>(model_.joints_.size());
    model_.joints_.push_back(j);
    model_.joints_[index].child_link = AddLink(*m.getLink(uj.child_link_name), index);
    return model_.joints_[index].child_link;
  }

  int AddLink(const urdf::Link& ul, int parent_joint) {
    Link l;
    l.name = ul.name;
    l.parent_joint = parent_joint;
    for (const auto& v : ul.visual_array) {
      AddShape(l.name, v->geometry, v->origin, v->material, l.visuals);
    }
    if (options_.load_collision) {
      for (const auto& c : ul.collision_array) {
        AddShape(l.name, c->geometry, c->origin, nullptr, l.collisions);
      }
    }
    if (ul.inertial) {
      l.has_inertia = true;
      l.mass_kg = ul.inertial->mass;
    } else if (!ul.visual_array.empty()) {
      Warn("link '" + l.name + "' has visuals but no <inertial> (mass 0: it cannot be simulated)");
    }
    model_.links_.push_back(std::move(l));
    return static_cast<int>(model_.links_.size()) - 1;
  }

  void AddShape(const std::string& link, const urdf::GeometrySharedPtr& g, const urdf::Pose& origin,
                const urdf::MaterialSharedPtr& material, std::vector<VisualGeometry>& out) {
    if (!g) {
      return;
    }
    VisualGeometry vg;
    vg.X_LG = ToIsometry(origin);
    if (material) {
      const auto& c = material->color;
      vg.rgba = Eigen::Vector4f(c.r, c.g, c.b, c.a);
    }
    vg.mesh = MakeShapeMesh(link, *g, vg.source);
    if (vg.mesh) {
      out.push_back(std::move(vg));
    }
  }

  MeshPtr MakeShapeMesh(const std::string& link, const urdf::Geometry& g, std::string& source) {
    switch (g.type) {
      case urdf::Geometry::BOX: {
        const auto& d = static_cast<const urdf::Box&>(g).dim;
        source = "box";
        return std::make_shared<const TriMesh>(
            MakeBox(Eigen::Vector3d(d.x, d.y, d.z).cast<float>()));
      }
      case urdf::Geometry::CYLINDER: {
        const auto& c = static_cast<const urdf::Cylinder&>(g);
        source = "cylinder";
        return std::make_shared<const TriMesh>(
            MakeCylinder(static_cast<float>(c.radius), static_cast<float>(c.length)));
      }
      case urdf::Geometry::SPHERE:
        source = "sphere";
        return std::make_shared<const TriMesh>(
            MakeSphere(static_cast<float>(static_cast<const urdf::Sphere&>(g).radius)));
      case urdf::Geometry::MESH:
        return LoadMesh(link, static_cast<const urdf::Mesh&>(g), source);
    }
    return nullptr;
  }

  MeshPtr LoadMesh(const std::string& link, const urdf::Mesh& mesh, std::string& source) {
    source = mesh.filename;
    const Eigen::Vector3f scale =
        Eigen::Vector3d(mesh.scale.x, mesh.scale.y, mesh.scale.z).cast<float>();
    try {
      return cache_.Load(options_.resolver.Resolve(mesh.filename, base_dir_), scale);
    } catch (const std::runtime_error& e) {
      const std::string msg = "link '" + link + "': mesh dropped: " + e.what();
      if (options_.strict_meshes) {
        throw std::runtime_error(what_ + ": " + msg);
      }
      Warn(msg);
      return nullptr;
    }
  }

  void ResolveMimics(const urdf::ModelInterface& m) {
    for (auto& j : model_.joints_) {
      const auto uj = m.getJoint(j.name);
      if (!uj->mimic) {
        continue;
      }
      const int leader = *model_.FindJoint(uj->mimic->joint_name);
      if (!IsMovable(model_.joints_[leader].type) || !IsMovable(j.type)) {
        Warn("joint '" + j.name + "': mimic of '" + uj->mimic->joint_name +
             "' ignored (both joints must be revolute, continuous or prismatic)");
        continue;
      }
      j.mimic_joint = leader;
      j.mimic_multiplier = uj->mimic->multiplier;
      j.mimic_offset = uj->mimic->offset;
    }
    // A chain of mimics must end at a joint with its own position.
    for (const auto& j : model_.joints_) {
      int at = j.mimic_joint;
      for (size_t steps = 0; at >= 0; ++steps) {
        if (steps > model_.joints_.size()) {
          throw std::runtime_error(what_ + ": joint '" + j.name + "': mimic joints form a cycle");
        }
        at = model_.joints_[at].mimic_joint;
      }
    }
  }

  void AssignPositions() {
    for (auto& j : model_.joints_) {
      if (IsMovable(j.type) && j.mimic_joint < 0) {
        j.q_index = model_.num_positions_++;
      }
    }
  }

  const std::string& what_;
  const fs::path& base_dir_;
  const RobotLoadOptions& options_;
  MeshCache& cache_;
  RobotModel model_;
};

RobotModel internal_RobotBuilder::Load(const std::string& xml, const fs::path& base_dir,
                                       const std::string& what, const RobotLoadOptions& options,
                                       MeshCache* cache) {
  const internal::UrdfOutline outline = internal::CheckUrdf(xml, what);
  std::vector<std::string> warnings;
  const auto urdf_model = ParseWithUrdfdom(xml, what, warnings);
  MeshCache local_cache;  // still shares files between the links of this one robot
  internal_RobotBuilder builder(what, base_dir, options, cache ? *cache : local_cache);
  RobotModel model = builder.Build(*urdf_model, outline);
  model.warnings_.insert(model.warnings_.begin(), warnings.begin(), warnings.end());
  return model;
}

RobotModel RobotModel::LoadUrdfString(const std::string& xml, const fs::path& base_dir,
                                      const RobotLoadOptions& options, MeshCache* cache) {
  return internal_RobotBuilder::Load(xml, base_dir, "<urdf string>", options, cache);
}

RobotModel RobotModel::LoadUrdfFile(const fs::path& path, const RobotLoadOptions& options,
                                    MeshCache* cache) {
  const std::vector<uint8_t> bytes = ReadFileBytes(path);
  const std::string xml(bytes.begin(), bytes.end());
  return internal_RobotBuilder::Load(xml, fs::absolute(path).parent_path(), path.string(), options,
                                     cache);
}

std::optional<int> RobotModel::FindLink(const std::string& name) const {
  for (size_t i = 0; i < links_.size(); ++i) {
    if (links_[i].name == name) {
      return static_cast<int>(i);
    }
  }
  return std::nullopt;
}

std::optional<int> RobotModel::FindJoint(const std::string& name) const {
  for (size_t i = 0; i < joints_.size(); ++i) {
    if (joints_[i].name == name) {
      return static_cast<int>(i);
    }
  }
  return std::nullopt;
}

std::vector<int> RobotModel::PositionJoints() const {
  std::vector<int> out(num_positions_, -1);
  for (size_t i = 0; i < joints_.size(); ++i) {
    if (joints_[i].q_index >= 0) {
      out[joints_[i].q_index] = static_cast<int>(i);
    }
  }
  return out;
}

std::vector<double> RobotModel::DefaultPositions() const {
  std::vector<double> q(num_positions_, 0.0);
  for (const auto& j : joints_) {
    if (j.q_index >= 0 && j.type != JointType::kContinuous) {
      q[j.q_index] = std::clamp(0.0, j.lower, j.upper);
    }
  }
  return q;
}

size_t RobotModel::TotalVisualTriangles() const {
  size_t n = 0;
  for (const auto& l : links_) {
    for (const auto& v : l.visuals) {
      n += v.mesh ? v.mesh->triangle_count() : 0;
    }
  }
  return n;
}

}  // namespace tandem::scene
