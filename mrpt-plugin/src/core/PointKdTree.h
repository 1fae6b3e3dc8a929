/* Multi-sensor place recognition (placerec). */
#pragma once
// Private to the library: nanoflann's k-d tree over a vector of points.

#include <Eigen/Core>
#include <nanoflann.hpp>

#include <vector>

namespace placerec
{
/** nanoflann's view of a point vector (the tree computes its own bounds). */
struct PointCloudView
{
	const std::vector<Eigen::Vector3f>& pts;
	size_t kdtree_get_point_count() const { return pts.size(); }
	float kdtree_get_pt(size_t i, size_t d) const { return pts[i][int(d)]; }
	template <class BBox>
	bool kdtree_get_bbox(BBox&) const
	{
		return false;
	}
};
using PointKdTree =
	nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, PointCloudView>, PointCloudView, 3, size_t>;

}  // namespace placerec
