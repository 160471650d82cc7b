#include "eva/app/points_csv.h"

#include <algorithm>
#include <fstream>

#include "eva/common/error.h"
#include "eva/common/text_fields.h"

namespace eva {

std::vector<Eigen::Vector3d> ReadPointsCsv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw Error(path + ": cannot open the points file");
  std::vector<Eigen::Vector3d> points;
  int columns[3] = {0, 1, 2};
  size_t width = 3;
  bool first = true;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    const std::vector<std::string> f = SplitFields(line);
    if (f.empty()) continue;
    const std::string where = path + ":" + std::to_string(number) + ": ";
    double probe;
    if (first && !ParseFiniteNumber(f[0], &probe)) {  // A header.
      first = false;
      width = f.size();
      for (int a = 0; a < 3; ++a) {
        const std::string name(1, "xyz"[a]);
        const auto it = std::find(f.begin(), f.end(), name);
        if (it == f.end()) throw Error(where + "the header has no column '" + name + "'");
        columns[a] = static_cast<int>(it - f.begin());
      }
      continue;
    }
    first = false;
    if (f.size() != width) {
      throw Error(where + "expected " + std::to_string(width) + " values, found " +
                  std::to_string(f.size()));
    }
    Eigen::Vector3d p;
    for (int a = 0; a < 3; ++a) {
      if (!ParseFiniteNumber(f[columns[a]], &p[a])) {
        throw Error(where + "'" + f[columns[a]] + "' is not a finite number");
      }
    }
    points.push_back(p);
  }
  if (points.empty()) throw Error(path + ": no points");
  return points;
}

}  // namespace eva
