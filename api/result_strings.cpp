#include "api/result_strings.h"

#include <utility>

namespace lass::api {

const char* to_string(RunStatus s) {
  return s == RunStatus::kFailed ? "failed" : "completed";
}

std::string termination_reason_string(const SimulationResult& r) {
  if (r.termination_reason == TerminationReason::kInitiaFailed) return "initia: " + r.initia_error;
  return lass::to_string(r.termination_reason);
}

const char* to_string(AbortOutcome o) {
  switch (o) {
    case AbortOutcome::kPending:
      return "";
    case AbortOutcome::kSuccess:
      return "success";
    case AbortOutcome::kMiss:
      return "miss";
    case AbortOutcome::kLoss:
      return "loss";
  }
  return "";
}

std::optional<std::string> to_string(CutoffReason c) {
  switch (c) {
    case CutoffReason::kNone:
      return std::nullopt;
    case CutoffReason::kTgo:
      return "tgo";
    case CutoffReason::kFuel:
      return "fuel";
  }
  return std::nullopt;
}

namespace {
constexpr std::pair<AbortMode, const char*> kModeNames[] = {{AbortMode::kLaunchSite, "launch_site"},
                                                            {AbortMode::kDownrange, "downrange"},
                                                            {AbortMode::kOrbit, "orbit"},
                                                            {AbortMode::kAuto, "auto"}};
}  // namespace

const char* to_string(AbortMode m) {
  for (const auto& [mode, name] : kModeNames)
    if (mode == m) return name;
  return "";
}

AbortMode abort_mode_from_string(const std::string& n) {
  for (const auto& [mode, name] : kModeNames)
    if (n == name) return mode;
  return AbortMode::kLaunchSite;
}

const char* to_string(AbortFailure f) {
  return f == AbortFailure::kOrbiterEngineOut ? "orbiter_engine_out" : "booster_shutdown";
}

}  // namespace lass::api
