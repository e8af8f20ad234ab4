#include "app/pipelines/teleop/teleop_mapper.hpp"

#include <cmath>

#include "app/pipelines/calibration/mapping_store.hpp"
#include "core/exo/exo_unit.hpp"

namespace seedumi {
namespace {

class LearnedMapper final : public TeleopMapper {
 public:
  explicit LearnedMapper(ReplayMapping mapping) : mapping_(std::move(mapping)) {}
  TeleopMapping kind() const override { return TeleopMapping::Learned; }
  const std::string& uid() const override { return mapping_.uid(); }
  void reset() override { mapping_.reset(); }
  std::optional<JointVector> command(const TimedEncoderReading& reading) override {
    return mapping_.command(reading);
  }

 private:
  ReplayMapping mapping_;
};

class SimIdealMapper final : public TeleopMapper {
 public:
  explicit SimIdealMapper(std::uint64_t seed) : exo_(seed) {}
  TeleopMapping kind() const override { return TeleopMapping::SimIdealDebug; }
  const std::string& uid() const override { return uid_; }
  void reset() override { has_valid_ = false; }
  std::optional<JointVector> command(const TimedEncoderReading& reading) override {
    JointVector e = reading.encoder_rad;
    for (std::size_t j = 0; j < kJointCount; ++j) {
      if (std::isfinite(e[j]))
        last_valid_rad_[j] = e[j];
      else if (has_valid_)
        e[j] = last_valid_rad_[j];
      else
        return std::nullopt;
    }
    has_valid_ = true;
    return exo_.static_inverse(e);
  }

 private:
  ExoskeletonUnit exo_;
  std::string uid_ = "sim-ideal-debug";
  JointVector last_valid_rad_{};
  bool has_valid_ = false;
};

}  // namespace

std::unique_ptr<TeleopMapper> learned_teleop_mapper(ReplayMapping mapping) {
  return std::make_unique<LearnedMapper>(std::move(mapping));
}

std::unique_ptr<TeleopMapper> load_learned_teleop_mapper(const DataRoot& root,
                                                         const Catalog& catalog,
                                                         const std::string& uid) {
  const StoredMapping m = find_stored_mapping(root, catalog, uid);
  const std::size_t k = stored_history_length(m.folder);
  return learned_teleop_mapper(
      ReplayMapping::load({ReplayMappingKind::Learned, m.folder}, k, m.record.uid));
}

std::unique_ptr<TeleopMapper> sim_ideal_debug_mapper(std::uint64_t robot_exo_seed) {
  return std::make_unique<SimIdealMapper>(robot_exo_seed);
}

}  // namespace seedumi
