// eva map query MAP (--points FILE.csv | x y z): interpolated distance and
// gradient at points, as CSV on stdout.
#include <iostream>
#include <memory>
#include <sstream>

#include "commands.h"
#include "eva/app/points_csv.h"
#include "eva/common/error.h"
#include "eva/map/esdf_interpolator.h"
#include "map_options.h"

namespace eva::cli {
namespace {

struct QueryArguments {
  MapArguments map;
  std::string interpolation = "tricubic";
  std::string points_file;
  std::vector<double> xyz;
  bool hessian = false;
};

void Run(const QueryArguments& args) {
  std::vector<Eigen::Vector3d> points;
  if (!args.points_file.empty() && !args.xyz.empty()) {
    throw Error("give either --points FILE or x y z, not both");
  }
  if (!args.points_file.empty()) {
    points = ReadPointsCsv(args.points_file);
  } else if (args.xyz.size() == 3) {
    points.emplace_back(args.xyz[0], args.xyz[1], args.xyz[2]);
    if (!points[0].allFinite()) throw Error("the query point must be finite");
  } else {
    throw Error("give a point as x y z, or --points FILE.csv");
  }
  const Interpolation interpolation = ParseInterpolation(args.interpolation);
  const Map map = LoadMapPrinting(args.map);
  const EsdfInterpolator interp(map.field(), interpolation);
  std::ostringstream out;
  out.precision(9);
  out << "x,y,z,distance,gx,gy,gz";
  if (args.hessian) out << ",hxx,hxy,hxz,hyy,hyz,hzz";
  out << "\n";
  int64_t outside = 0;
  for (const auto& p : points) {
    const DistanceSample s = interp.Evaluate(p);
    outside += s.in_bounds ? 0 : 1;
    out << p.x() << "," << p.y() << "," << p.z() << "," << s.distance_m << "," << s.gradient.x()
        << "," << s.gradient.y() << "," << s.gradient.z();
    if (args.hessian) {
      const Eigen::Matrix3d& h = s.hessian;
      out << "," << h(0, 0) << "," << h(0, 1) << "," << h(0, 2) << "," << h(1, 1) << "," << h(1, 2)
          << "," << h(2, 2);
    }
    out << "\n";
  }
  std::cout << out.str();
  if (outside > 0) {
    std::cerr << "eva: " << outside << " of " << points.size()
              << " points lie outside the map; their values are those of the nearest point "
                 "inside\n";
  }
}

}  // namespace

void AddMapQuery(CLI::App* parent) {
  auto* cmd = parent->add_subcommand("query", "Distance and gradient of the ESDF at points");
  auto args = std::make_shared<QueryArguments>();
  args->map.Register(cmd);
  cmd->add_option("xyz", args->xyz, "A query point x y z (metres)")->expected(3);
  cmd->add_option("--points", args->points_file, "CSV file of query points x,y,z");
  cmd->add_option("--interp", args->interpolation, "tricubic or trilinear")->capture_default_str();
  cmd->add_flag("--hessian", args->hessian, "Also print the Hessian hxx,hxy,hxz,hyy,hyz,hzz");
  cmd->callback([args] { Run(*args); });
}

}  // namespace eva::cli
