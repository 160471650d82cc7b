// Reading points from CSV files: query points, references, waypoints.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace eva {

// Rows of comma (or semicolon, tab, space) separated numbers; '#' starts a
// comment. With a header line, the columns named x, y and z are read and
// every row must have as many fields as the header (e.g. eva's own
// reference.csv); without one, every row must be exactly "x,y,z". Throws
// eva::Error naming the file and line of the first bad row.
std::vector<Eigen::Vector3d> ReadPointsCsv(const std::string& path);

}  // namespace eva
