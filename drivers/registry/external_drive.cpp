#include "drivers/registry/external_drive.hpp"

#include <nlohmann/json.hpp>

namespace seedumi {

std::optional<SimLatencyParams> drive_robot_externally(RigConfig& config,
                                                       const ExternalDriveOptions& o) {
  std::optional<SimLatencyParams> latency;
  for (auto& [role, spec] : config.roles) {
    if (spec.driver != "sim") continue;
    nlohmann::json p = spec.params.json();
    p["robot_drive"] = "external";
    if (o.transport_delay_ms >= 0) p["hand_transport_delay_ms"] = o.transport_delay_ms;
    if (o.servo_delay_ms >= 0) p["servo_delay_ms"] = o.servo_delay_ms;
    const std::string context = spec.params.context();
    spec.params = DriverParams(p, context);
    if (role != RigRole::RobotHand) continue;
    SimLatencyParams l;
    if (p.contains("config"))
      l = load_sim_rig_config(config.base_dir() / p["config"].get<std::string>()).latency;
    if (p.contains("hand_transport_delay_ms"))
      l.hand_transport_delay_ms = p["hand_transport_delay_ms"].get<double>();
    if (p.contains("servo_delay_ms")) l.servo_delay_ms = p["servo_delay_ms"].get<double>();
    latency = l;
  }
  return latency;
}

}  // namespace seedumi
