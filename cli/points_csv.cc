#include "points_csv.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "eva/common/error.h"

namespace eva::cli {
namespace {

std::vector<std::string> Fields(std::string line) {
  const auto hash = line.find('#');
  if (hash != std::string::npos) line.erase(hash);
  for (char& c : line) {
    if (c == ',' || c == ';' || c == '\t' || c == '\r') c = ' ';
  }
  std::istringstream words(line);
  std::vector<std::string> fields;
  std::string w;
  while (words >> w) fields.push_back(w);
  return fields;
}

bool ParseNumber(const std::string& s, double* v) {
  size_t used = 0;
  try {
    *v = std::stod(s, &used);
  } catch (const std::exception&) {
    return false;
  }
  return used == s.size() && std::isfinite(*v);
}

}  // namespace

std::vector<Eigen::Vector3d> ReadPointsCsv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw Error(path + ": cannot open the points file");
  std::vector<Eigen::Vector3d> points;
  int columns[3] = {0, 1, 2};
  size_t width = 3;
  bool first = true;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    const std::vector<std::string> f = Fields(line);
    if (f.empty()) continue;
    const std::string where = path + ":" + std::to_string(number) + ": ";
    double probe;
    if (first && !ParseNumber(f[0], &probe)) {  // A header.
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
      if (!ParseNumber(f[columns[a]], &p[a])) {
        throw Error(where + "'" + f[columns[a]] + "' is not a finite number");
      }
    }
    points.push_back(p);
  }
  if (points.empty()) throw Error(path + ": no points");
  return points;
}

}  // namespace eva::cli
