#include "eva/app/flight_directory.h"

#include <cstdio>

#include "eva/common/atomic_file.h"
#include "eva/log/trajectory_io.h"
#include "eva/sim/flight_summary_json.h"

namespace eva {

std::vector<std::string> FlightFileNames(const FlightFiles& files) {
  std::vector<std::string> names = {"flight.csv", "plans.csv", "reference.csv", "summary.json"};
  if (files.bag) names.push_back("flight.bag");
  if (files.mcap) names.push_back("flight.mcap");
  return names;
}

namespace {

std::string PlansCsv(const FlightLog& log) {
  std::string out =
      "plan,t_plan,reference,solve_ms,iterations,evaluations,cost,status,knot,t,x,y,z,vx,vy,"
      "vz,ax,ay,az,"
      "theta,"
      "theta_rate,eta,distance\n";
  char row[512];
  for (size_t p = 0; p < log.plans.size(); ++p) {
    const FlightPlan& plan = log.plans[p];
    for (size_t k = 0; k < plan.knots.size(); ++k) {
      const MpccKnotSample& s = plan.knots[k];
      std::snprintf(
          row, sizeof(row),
          "%zu,%.3f,%d,%.4f,%d,%d,%.6g,%s,%zu,%.3f,%.6f,%.6f,%.6f,%.5f,%.5f,%.5f,%.5f,%.5f,"
          "%.5f,%.5f,%.5f,%.4f,%.4f\n",
          p, plan.t_s, plan.reference_index, plan.summary.solve_ms, plan.summary.iterations,
          plan.summary.evaluations, plan.summary.final_cost,
          LocalPlanStatusName(plan.summary.status).c_str(), k, plan.t_s + s.t_s, s.position_m.x(),
          s.position_m.y(), s.position_m.z(), s.velocity_mps.x(), s.velocity_mps.y(),
          s.velocity_mps.z(), s.acceleration_mps2.x(), s.acceleration_mps2.y(),
          s.acceleration_mps2.z(), s.theta_s, s.theta_rate, s.eta, s.distance_m);
      out += row;
    }
  }
  return out;
}

std::string ReferenceCsv(const FlightLog& log) {
  std::string out =
      "reference,t_planned,reason,ok,plan_ms,astar_ms,mpc_iterations,clearance_retries,theta,x,y,"
      "z\n";
  char row[256];
  for (size_t r = 0; r < log.references.size(); ++r) {
    const FlightReference& ref = log.references[r];
    const auto& knots = ref.reference.knots();
    if (knots.empty()) {
      std::snprintf(row, sizeof(row), "%zu,%.3f,%s,0,%.3f,%.3f,0,0,,,,\n", r, ref.t_s,
                    ref.reason.c_str(), ref.plan_ms, ref.astar_ms);
      out += row;
    }
    for (size_t k = 0; k < knots.size(); ++k) {
      std::snprintf(row, sizeof(row), "%zu,%.3f,%s,1,%.3f,%.3f,%d,%d,%.3f,%.6f,%.6f,%.6f\n", r,
                    ref.t_s, ref.reason.c_str(), ref.plan_ms, ref.astar_ms, ref.mpc_iterations,
                    ref.clearance_retries, k * ref.reference.dt_s(), knots[k].x(), knots[k].y(),
                    knots[k].z());
      out += row;
    }
  }
  return out;
}

}  // namespace

nlohmann::json FlightSummaryFileJson(const nlohmann::json& run, const FlightSummary& summary) {
  nlohmann::json j = run;
  j.update(FlightSummaryJson(summary));
  return j;
}

void WriteFlightDirectory(const std::string& dir, const FlightLog& log, const FlightFiles& files,
                          bool overwrite, const nlohmann::json& run) {
  const std::string d = dir + "/";
  WriteTrajectory(d + "flight.csv", log.flown, "csv", overwrite);
  WriteFileAtomically(d + "plans.csv", overwrite, PlansCsv(log));
  WriteFileAtomically(d + "reference.csv", overwrite, ReferenceCsv(log));
  if (files.bag) WriteTrajectory(d + "flight.bag", log.flown, "bag", overwrite);
  if (files.mcap) {
    std::vector<TimedPath> plans;
    for (const FlightPlan& p : log.plans) {
      TimedPath path;
      path.t_s = p.t_s;
      for (const MpccKnotSample& k : p.knots) {
        path.positions_m.push_back(k.position_m);
        path.times_s.push_back(p.t_s + k.t_s);
      }
      plans.push_back(std::move(path));
    }
    WriteFlightMcap(d + "flight.mcap", log.flown, plans, overwrite);
  }
  WriteFileAtomically(d + "summary.json", overwrite,
                      FlightSummaryFileJson(run, log.summary).dump(2) + "\n");
}

}  // namespace eva
