#include "eva/sim/planner_registry.h"

#include <cmath>

#include "eva/common/error.h"
#include "eva/plan/high_level_mpcc.h"
#include "eva/plan/sddm_governor.h"
#include "eva/sim/flight.h"
#include "eva/sim/original_profile.h"

namespace eva {
namespace {

// The High-level MPCC as the loop's local planner: each new reference starts
// at the vehicle, so progress restarts at 0 on it.
class MpccPlanner : public LocalPlanner {
 public:
  MpccPlanner(const EsdfInterpolator& field, const ReferenceTrajectory& reference,
              const HighLevelMpccOptions& options)
      : mpcc_(field, reference, options) {}
  LocalPlanSummary Solve(const MpccState& initial) override { return mpcc_.Solve(initial); }
  std::vector<MpccKnotSample> Horizon() const override { return mpcc_.Horizon(); }
  double SetReference(const ReferenceTrajectory& reference, double theta_reached_s,
                      const Eigen::Vector3d& /*progress_point_m*/) override {
    mpcc_.SetReference(reference, theta_reached_s);  // Keeps the warm start.
    return 0.0;
  }
  void ResetWarmStart() override { mpcc_.ResetWarmStart(); }

 private:
  HighLevelMpcc mpcc_;
};

template <typename Entry>
const Entry& Find(const std::vector<Entry>& entries, const std::string& name, const char* what) {
  std::string names;
  for (const Entry& e : entries) {
    if (e.name == name) return e;
    names += (names.empty() ? "" : ", ") + e.name;
  }
  throw Error(std::string("unknown ") + what + " '" + name + "' (" + names + ")");
}

template <typename Entry>
void AddOrReplace(std::vector<Entry>* entries, Entry entry) {
  for (Entry& e : *entries) {
    if (e.name == entry.name) {
      e = std::move(entry);
      return;
    }
  }
  entries->push_back(std::move(entry));
}

template <typename Entry>
std::vector<std::string> Names(const std::vector<Entry>& entries) {
  std::vector<std::string> names;
  for (const Entry& e : entries) names.push_back(e.name);
  return names;
}

}  // namespace

PlannerRegistry PlannerRegistry::BuiltIn() {
  PlannerRegistry r;
  r.Add(PlannerEntry{"mpcc",
                     "the paper's High-level MPCC (EASA)",
                     [](const LocalPlannerInputs& in) -> std::unique_ptr<LocalPlanner> {
                       return std::make_unique<MpccPlanner>(in.field, in.reference,
                                                            in.options.mpcc);
                     },
                     {}});
  r.Add(PlannerEntry{
      "sddm", "the SDDM reference governor (the paper's baseline)",
      [](const LocalPlannerInputs& in) -> std::unique_ptr<LocalPlanner> {
        return std::make_unique<SddmGovernor>(in.known_map, in.reference, in.options.sddm);
      },
      [](const FlightOptions& o, std::string* error) {
        std::string e;
        if (std::abs(o.sddm.dt_s - o.mpcc.dt_s) > 1e-12) {
          e = "flight: sddm.dt_s must equal mpcc.dt_s (the loop's planning period)";
        } else if (o.sensing.unknown_is_occupied) {
          // SDDM's distance index is over every occupied voxel: all unseen space.
          e = "flight: sensing.unknown_is_occupied is for the MPCC planner, not SDDM";
        }
        if (e.empty()) return true;
        if (error != nullptr) *error = e;
        return false;
      }});
  r.Add(ProfileEntry{"default", "the paper's formulation with eva's corrections",
                     [](FlightOptions*) {}});
  r.Add(ProfileEntry{"original", "the authors' released code (docs/original-planner.md)",
                     ApplyOriginalProfile});
  return r;
}

void PlannerRegistry::Add(PlannerEntry planner) { AddOrReplace(&planners_, std::move(planner)); }
void PlannerRegistry::Add(ProfileEntry profile) { AddOrReplace(&profiles_, std::move(profile)); }

const PlannerEntry& PlannerRegistry::Planner(const std::string& name) const {
  return Find(planners_, name, "planner");
}

const ProfileEntry& PlannerRegistry::Profile(const std::string& name) const {
  return Find(profiles_, name, "profile");
}

std::vector<std::string> PlannerRegistry::PlannerNames() const { return Names(planners_); }
std::vector<std::string> PlannerRegistry::ProfileNames() const { return Names(profiles_); }

bool PlannerRegistry::Check(const FlightOptions& options, std::string* error) const {
  try {
    Profile(options.profile);
    const PlannerEntry& planner = Planner(options.planner);
    return !planner.check || planner.check(options, error);
  } catch (const Error& e) {
    if (error != nullptr) *error = e.what();
    return false;
  }
}

FlightOptions ProfileOptions(const std::string& name, const PlannerRegistry& registry) {
  FlightOptions options;
  registry.Profile(name).apply(&options);
  options.profile = name;
  return options;
}

}  // namespace eva
