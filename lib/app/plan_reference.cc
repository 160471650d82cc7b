#include "eva/app/plan_reference.h"

#include <algorithm>
#include <sstream>

#include "eva/app/fly.h"
#include "eva/common/atomic_file.h"
#include "eva/common/error.h"
#include "eva/map/esdf_slice_image.h"

namespace eva {

ReferenceReport PlanReferenceOnMap(const ReferenceRequest& request) {
  std::optional<Eigen::Vector3d> start = request.start_m, goal = request.goal_m;
  if (!start || !goal) {
    const std::optional<Scenario> scenario = request.map.FindScenario();
    if (!scenario) throw Error("give a start and a goal, or a scenario file");
    if (!start) start = scenario->start_m;
    if (!goal) goal = scenario->goal_m;
  }
  if (!start->allFinite()) throw Error("the start must be three finite numbers");
  if (!goal->allFinite()) throw Error("the goal must be three finite numbers");
  std::string error;
  if (!request.planner.IsValid(&error)) throw Error(error);
  ReferenceReport r{request.map.Resolve({*start, *goal}), *start, *goal, request.planner, {}};
  r.plan = PlanReference(r.map.field(), r.start_m, r.goal_m, r.options);
  const AStarStatus status = r.plan.astar.status;
  if (status == AStarStatus::kStartOutsideMap || status == AStarStatus::kGoalOutsideMap ||
      status == AStarStatus::kStartBlocked || status == AStarStatus::kGoalBlocked) {
    throw Error(r.plan.astar.message);
  }
  return r;
}

nlohmann::json ReferenceReport::Json() const {
  nlohmann::json j;
  j["map"] = map.summary().path;
  j["map_bounds"] = MapBoundsJson(map);
  j["start"] = Vec3Json(start_m);
  j["goal"] = Vec3Json(goal_m);
  j["astar"] = {{"status", AStarStatusName(plan.astar.status)},
                {"message", plan.astar.message},
                {"expansions", plan.astar.expansions},
                {"time_ms", plan.astar.time_ms},
                {"cells", plan.cells.size()},
                {"path_length_m", plan.astar.path_length_m},
                {"clearance_m", options.astar.clearance_m}};
  if (!ok()) return j;
  j["guide"] = {{"points", plan.guide.points.size()},
                {"vertices", plan.guide.vertices.size()},
                {"length_m", plan.guide.length_m},
                {"min_clearance_m", plan.guide_min_clearance_m}};
  j["reference_clearance"] = {{"required_m", options.reference_clearance_m},
                              {"reached", plan.clearance_reached},
                              {"retries", plan.clearance_retries}};
  j["reference"] = {{"horizon", plan.reference.horizon()},
                    {"dt_s", plan.reference.dt_s()},
                    {"duration_s", plan.reference.duration_s()},
                    {"length_m", plan.reference.LengthM()},
                    {"min_clearance_m", plan.reference_min_clearance_m}};
  j["low_level_mpc"] = {{"iterations", plan.mpc.iterations},
                        {"initial_cost", plan.mpc.initial_cost},
                        {"final_cost", plan.mpc.final_cost},
                        {"similarity_cost", plan.mpc.similarity_cost},
                        {"collision_cost", plan.mpc.collision_cost},
                        {"smoothness_cost", plan.mpc.smoothness_cost},
                        {"termination", plan.mpc.termination},
                        {"converged", plan.mpc.converged},
                        {"time_ms", plan.mpc.solve_ms}};
  j["total_ms"] = plan.total_ms;
  return j;
}

std::string ReferenceReport::GuideCsv() const {
  std::ostringstream s;
  s.precision(9);
  s << "i,x,y,z\n";
  for (size_t i = 0; i < plan.guide.points.size(); ++i) {
    const auto& p = plan.guide.points[i];
    s << i << "," << p.x() << "," << p.y() << "," << p.z() << "\n";
  }
  return s.str();
}

std::string ReferenceReport::ReferenceCsv() const {
  const EsdfInterpolator esdf(map.field(), options.interpolation);
  const ReferenceTrajectory& r = plan.reference;
  std::ostringstream s;
  s.precision(9);
  s << "theta,x,y,z,dx,dy,dz,distance\n";
  for (int i = 0; i <= r.horizon(); ++i) {
    const double theta = i * r.dt_s();
    const Eigen::Vector3d p = r.knots()[i];
    // The input that brought the model to knot i (the first knot: the next one).
    const Eigen::Vector3d d = r.Derivative(i == 0 ? 0.0 : theta - 0.5 * r.dt_s());
    s << theta << "," << p.x() << "," << p.y() << "," << p.z() << "," << d.x() << "," << d.y()
      << "," << d.z() << "," << esdf.Distance(p) << "\n";
  }
  return s.str();
}

std::string ReferenceReport::Text() const {
  std::ostringstream s;
  s.precision(3);
  s << "A* " << plan.astar.expansions << " expansions in " << plan.astar.time_ms << " ms, guide "
    << plan.guide.length_m << " m (" << plan.guide.points.size() << " points), min clearance "
    << plan.guide_min_clearance_m << " m\n"
    << plan.mpc.BriefReport() << "\n"
    << "reference " << plan.reference.LengthM() << " m over " << plan.reference.duration_s()
    << " s, min clearance " << plan.reference_min_clearance_m << " m";
  return s.str();
}

std::vector<std::string> ReferenceFileNames() {
  return {"guide.csv", "reference.csv", "summary.json", "reference.png"};
}

void WriteReferenceDirectory(const std::string& dir, const ReferenceReport& r, bool overwrite) {
  CreateOutputDirectory(dir);
  const std::string d = dir + "/";
  if (!r.ok()) {
    WriteFileAtomically(d + "summary.json", overwrite, r.Json().dump(2) + "\n");
    return;
  }
  WriteFileAtomically(d + "guide.csv", overwrite, r.GuideCsv());
  WriteFileAtomically(d + "reference.csv", overwrite, r.ReferenceCsv());
  WriteFileAtomically(d + "summary.json", overwrite, r.Json().dump(2) + "\n");
  // A picture: the ESDF at the start's height with the guide and the reference.
  const Esdf& field = r.map.field();
  SliceImageOptions picture;
  picture.z_m =
      std::clamp(r.start_m.z(), field.spec().origin_m.z(), field.spec().MaxCorner().z() - 1e-6);
  picture.max_distance_m = 2.0;
  picture.overlays.push_back({r.plan.guide.points, {0, 220, 255}, "guide (A*)"});
  picture.overlays.push_back(
      {r.plan.reference.knots(), {230, 30, 30}, "reference (Low-level MPC)"});
  RenderEsdfSlice(field, picture).WritePng(d + "reference.png", overwrite);
}

}  // namespace eva
