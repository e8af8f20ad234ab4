#pragma once
// A hand (or exoskeleton layer) loaded from URDF: the kinematic tree, each
// link's visual geometry merged into one mesh in the link frame, and forward
// kinematics from a joint vector in HandLayout order to per-link world
// transforms. Joints are matched to the layout by name, so the URDF's order
// does not matter; the human hand and the exoskeleton URDFs share names.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/hand/hand_layout.hpp"
#include "core/model/geometry.hpp"

namespace seedumi::model {

enum class JointType : std::uint8_t { Revolute = 0, Prismatic, Fixed };

struct ModelJoint {
  std::string name;
  JointType type = JointType::Fixed;
  std::size_t parent_link = 0;
  std::size_t child_link = 0;
  RigidTransform origin;                    // child frame at zero, in the parent link frame
  Vec3 axis{1, 0, 0};                       // unit, in the joint frame
  std::optional<std::size_t> layout_index;  // position in the joint vector; none for fixed joints
};

struct ModelLink {
  std::string name;
  std::optional<std::size_t> parent_joint;  // none for the root
  TriangleMesh mesh;                        // every <visual> of the link, in the link frame
  Aabb bounds;                              // of mesh; empty when the link has no visual
};

class HandModel {
 public:
  // Throws IoError (file missing), FormatError (not a URDF, a broken mesh) or
  // ConfigError (a movable joint the layout does not know, a layout joint the
  // file lacks, an unsupported joint or geometry type); every message names
  // the file and the joint or link.
  static HandModel load_urdf(const std::filesystem::path& urdf_file,
                             const HandLayout& layout = HandLayout::wuji());

  const std::string& name() const { return name_; }
  const std::filesystem::path& source() const { return source_; }
  std::size_t joint_vector_size() const { return joint_vector_size_; }
  // Links in tree order: a parent always comes before its children; 0 is the root.
  const std::vector<ModelLink>& links() const { return links_; }
  const std::vector<ModelJoint>& joints() const { return joints_; }
  std::optional<std::size_t> link_index(std::string_view link_name) const;
  std::optional<std::size_t> joint_index(std::string_view joint_name) const;
  std::size_t mesh_link_count() const;  // links with visual geometry

  // World transform of every link (index as links()) for joint angles in
  // layout order (rad; metres for prismatic joints). ConfigError when the
  // vector's size is not joint_vector_size() or a value is not finite.
  void forward_kinematics(std::span<const double> joint_values,
                          std::vector<RigidTransform>& link_world) const;
  std::vector<RigidTransform> forward_kinematics(std::span<const double> joint_values) const;

 private:
  std::string name_;
  std::filesystem::path source_;
  std::size_t joint_vector_size_ = 0;
  std::vector<ModelLink> links_;
  std::vector<ModelJoint> joints_;
};

// Nearest link whose (transformed) bounding box the ray meets; ray in world
// coordinates, link_world from forward_kinematics. Links without geometry are
// skipped.
struct LinkHit {
  std::size_t link = 0;
  double distance = 0.0;  // ray parameter at entry
};
std::optional<LinkHit> pick_link(const HandModel& model, std::span<const RigidTransform> link_world,
                                 const Ray& world_ray);

}  // namespace seedumi::model
