#include "core/model/hand_model.hpp"

#include <cmath>
#include <deque>
#include <map>
#include <memory>

#include <urdf_parser/urdf_parser.h>
#include <Eigen/Geometry>

#include "core/errors.hpp"
#include "core/model/mesh_file.hpp"

namespace seedumi::model {
namespace {

RigidTransform from_eigen(const Eigen::Isometry3d& t) {
  RigidTransform out;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) out.rotation[r * 3 + c] = t.linear()(r, c);
    out.translation[r] = t.translation()(r);
  }
  return out;
}

RigidTransform from_urdf(const urdf::Pose& pose) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translate(Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z));
  t.rotate(Eigen::Quaterniond(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z)
               .normalized());
  return from_eigen(t);
}

std::string where(const std::filesystem::path& file) {
  return file.string() + ": ";
}

// Mesh paths in the URDF are relative to the URDF's folder (file:// accepted);
// package:// would need a ROS package index, which the studio does not have.
std::filesystem::path resolve_mesh(const std::filesystem::path& urdf_file, const std::string& name,
                                   const std::string& link) {
  std::string path = name;
  if (path.rfind("file://", 0) == 0) path = path.substr(7);
  if (path.find("://") != std::string::npos) {
    throw ConfigError(where(urdf_file) + "link '" + link + "': mesh URI '" + name +
                      "' is not supported (use a path relative to the URDF)");
  }
  std::filesystem::path p(path);
  return p.is_absolute() ? p : urdf_file.parent_path() / p;
}

TriangleMesh visual_mesh(const std::filesystem::path& urdf_file, const urdf::Geometry& geometry,
                         const std::string& link) {
  switch (geometry.type) {
    case urdf::Geometry::BOX: {
      const auto& b = static_cast<const urdf::Box&>(geometry);
      return make_box({b.dim.x, b.dim.y, b.dim.z});
    }
    case urdf::Geometry::SPHERE:
      return make_sphere(static_cast<const urdf::Sphere&>(geometry).radius);
    case urdf::Geometry::CYLINDER: {
      const auto& c = static_cast<const urdf::Cylinder&>(geometry);
      return make_cylinder(c.radius, c.length);
    }
    case urdf::Geometry::MESH: {
      const auto& m = static_cast<const urdf::Mesh&>(geometry);
      return load_mesh_file(resolve_mesh(urdf_file, m.filename, link),
                            {m.scale.x, m.scale.y, m.scale.z});
    }
  }
  throw ConfigError(where(urdf_file) + "link '" + link +
                    "' has a geometry type the view cannot draw");
}

JointType joint_type(const std::filesystem::path& urdf_file, const urdf::Joint& joint) {
  switch (joint.type) {
    case urdf::Joint::REVOLUTE:
    case urdf::Joint::CONTINUOUS:
      return JointType::Revolute;
    case urdf::Joint::PRISMATIC:
      return JointType::Prismatic;
    case urdf::Joint::FIXED:
      return JointType::Fixed;
    default:
      throw ConfigError(where(urdf_file) + "joint '" + joint.name +
                        "' is floating, planar or of unknown type; only revolute, continuous, "
                        "prismatic and fixed joints are supported");
  }
}

}  // namespace

HandModel HandModel::load_urdf(const std::filesystem::path& urdf_file, const HandLayout& layout) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(urdf_file, ec)) {
    throw IoError("URDF file " + urdf_file.string() + " does not exist");
  }
  const urdf::ModelInterfaceSharedPtr urdf = urdf::parseURDFFile(urdf_file.string());
  if (!urdf || !urdf->getRoot()) {
    throw FormatError(where(urdf_file) + "not a valid URDF (urdfdom could not parse it)");
  }

  HandModel model;
  model.name_ = urdf->getName();
  model.source_ = urdf_file;
  model.joint_vector_size_ = layout.joint_count();
  std::vector<bool> layout_seen(layout.joint_count(), false);

  // Breadth-first from the root, so every parent precedes its children.
  std::deque<std::pair<urdf::LinkConstSharedPtr, std::optional<std::size_t>>> queue;
  queue.emplace_back(urdf->getRoot(), std::nullopt);
  while (!queue.empty()) {
    auto [link, parent_joint] = queue.front();
    queue.pop_front();
    const std::size_t index = model.links_.size();
    ModelLink out;
    out.name = link->name;
    out.parent_joint = parent_joint;
    for (const urdf::VisualSharedPtr& visual : link->visual_array) {
      if (!visual || !visual->geometry) continue;
      out.mesh.append(visual_mesh(urdf_file, *visual->geometry, link->name),
                      from_urdf(visual->origin));
    }
    out.bounds = out.mesh.bounds();
    if (parent_joint) model.joints_[*parent_joint].child_link = index;
    model.links_.push_back(std::move(out));

    for (const urdf::JointSharedPtr& joint : link->child_joints) {
      ModelJoint j;
      j.name = joint->name;
      j.type = joint_type(urdf_file, *joint);
      j.parent_link = index;
      j.origin = from_urdf(joint->parent_to_joint_origin_transform);
      if (j.type != JointType::Fixed) {
        Eigen::Vector3d axis(joint->axis.x, joint->axis.y, joint->axis.z);
        if (axis.norm() < 1e-9) {
          throw ConfigError(where(urdf_file) + "joint '" + j.name + "' has a zero axis");
        }
        axis.normalize();
        j.axis = {axis.x(), axis.y(), axis.z()};
        j.layout_index = layout.index_of(j.name);
        if (!j.layout_index) {
          throw ConfigError(where(urdf_file) + "joint '" + j.name +
                            "' is not a joint of the hand layout");
        }
        layout_seen[*j.layout_index] = true;
      }
      urdf::LinkConstSharedPtr child = urdf->getLink(joint->child_link_name);
      if (!child) {
        throw FormatError(where(urdf_file) + "joint '" + j.name + "' names a missing child link '" +
                          joint->child_link_name + "'");
      }
      model.joints_.push_back(std::move(j));
      queue.emplace_back(child, model.joints_.size() - 1);
    }
  }
  for (std::size_t i = 0; i < layout_seen.size(); ++i) {
    if (!layout_seen[i]) {
      throw ConfigError(where(urdf_file) + "hand layout joint '" +
                        std::string(layout.joint(i).name) + "' is missing from the URDF");
    }
  }
  return model;
}

std::optional<std::size_t> HandModel::link_index(std::string_view link_name) const {
  for (std::size_t i = 0; i < links_.size(); ++i) {
    if (links_[i].name == link_name) return i;
  }
  return std::nullopt;
}

std::optional<std::size_t> HandModel::joint_index(std::string_view joint_name) const {
  for (std::size_t i = 0; i < joints_.size(); ++i) {
    if (joints_[i].name == joint_name) return i;
  }
  return std::nullopt;
}

std::size_t HandModel::mesh_link_count() const {
  std::size_t n = 0;
  for (const ModelLink& l : links_) n += l.mesh.empty() ? 0 : 1;
  return n;
}

void HandModel::forward_kinematics(std::span<const double> joint_values,
                                   std::vector<RigidTransform>& link_world) const {
  if (joint_values.size() != joint_vector_size_) {
    throw ConfigError("forward kinematics of " + source_.filename().string() + ": got " +
                      std::to_string(joint_values.size()) + " joint values, the hand has " +
                      std::to_string(joint_vector_size_));
  }
  link_world.resize(links_.size());
  link_world[0] = RigidTransform{};
  // Tree order: the parent's transform is final before the child's is computed.
  for (std::size_t i = 1; i < links_.size(); ++i) {
    const ModelJoint& j = joints_[*links_[i].parent_joint];
    RigidTransform motion;
    if (j.layout_index) {
      const double q = joint_values[*j.layout_index];
      if (!std::isfinite(q)) {
        throw ConfigError("forward kinematics: joint '" + j.name + "' value is not finite");
      }
      const Eigen::Vector3d axis(j.axis[0], j.axis[1], j.axis[2]);
      Eigen::Isometry3d m = Eigen::Isometry3d::Identity();
      if (j.type == JointType::Revolute) {
        m.rotate(Eigen::AngleAxisd(q, axis));
      } else {
        m.translate(q * axis);
      }
      motion = from_eigen(m);
    }
    link_world[i] = link_world[j.parent_link] * j.origin * motion;
  }
}

std::vector<RigidTransform> HandModel::forward_kinematics(
    std::span<const double> joint_values) const {
  std::vector<RigidTransform> out;
  forward_kinematics(joint_values, out);
  return out;
}

std::optional<LinkHit> pick_link(const HandModel& model, std::span<const RigidTransform> link_world,
                                 const Ray& world_ray) {
  std::optional<LinkHit> best;
  const auto& links = model.links();
  for (std::size_t i = 0; i < links.size() && i < link_world.size(); ++i) {
    if (links[i].bounds.empty()) continue;
    // In the link frame the box is axis-aligned; a rigid map keeps the ray parameter.
    const RigidTransform to_local = link_world[i].inverse();
    const Ray local{to_local.apply(world_ray.origin), to_local.rotate(world_ray.direction)};
    if (auto t = intersect(local, links[i].bounds); t && (!best || *t < best->distance)) {
      best = LinkHit{i, *t};
    }
  }
  return best;
}

}  // namespace seedumi::model
