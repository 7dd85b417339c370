#pragma once
// The TSDF's zero level set, from observed voxels only.
//
// extractSurfaceMesh: surface nets. A cell is the cube between 8 neighbouring voxel centres; it
// is used only if all 8 voxels are observed and their signs differ (negative = inside). Its
// vertex is the mean of the linearly interpolated zero crossings on its 12 edges. Each voxel edge
// with a sign change yields a quad joining the 4 cells around it, if all 4 are used; so the mesh
// is closed wherever the surface and all its neighbouring voxels are observed, and open along
// the border of the observed region. Triangles are counter-clockwise seen from outside (the
// side of positive TSDF). Vertices in the world frame.
//
// extractSurfacePoints: one point per voxel edge with a sign change between two observed voxels
// (linear interpolation, like Open3D's ExtractPointCloud without its 0.98 filter), normal =
// normalised TSDF gradient (central differences over observed neighbours, interpolated along
// the edge), pointing to free space.
#include "apm/core/point_cloud.hpp"
#include "apm/core/triangle_mesh.hpp"
#include "apm/core/tsdf_volume.hpp"

namespace apm::core {

[[nodiscard]] TriangleMesh extractSurfaceMesh(const TsdfVolume& volume);
[[nodiscard]] PointCloud extractSurfacePoints(const TsdfVolume& volume);

}  // namespace apm::core
