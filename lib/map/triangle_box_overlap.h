// Exact overlap test between a triangle and an axis-aligned box, by the
// separating-axis theorem with the 13 candidate axes of Akenine-Moeller
// ("Fast 3D Triangle-Box Overlap Testing", JGT 2001): the 3 box normals, the
// triangle normal and the 9 cross products of box and triangle edges. Boxes
// and triangles that only touch count as overlapping.
#pragma once

#include <Eigen/Core>

namespace eva::internal {

bool TriangleOverlapsBox(const Eigen::Vector3d& box_centre, const Eigen::Vector3d& box_half_size,
                         const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                         const Eigen::Vector3d& c);

}  // namespace eva::internal
