/* Multi-sensor place recognition (placerec). */
#pragma once

#include <placerec/config/OptionsBase.h>

namespace placerec
{
/** The pose graph of a drive: how much its odometry edges are trusted and
 * how MRPT's sparse Levenberg-Marquardt optimises it. */
struct PoseGraphOptions : public OptionsBase<PoseGraphOptions>
{
	static constexpr const char* kSection = "pose_graph";

	/** Odometry edge standard deviation: a constant part plus a part that
	 * grows with the distance travelled along the edge. */
	double odometry_sigma_m = 0.02;
	double odometry_sigma_per_m = 0.02;
	double odometry_sigma_deg = 0.1;
	double odometry_sigma_deg_per_m = 0.1;
	/** Loop edges: their information (from the verification's inliers)
	 * never claims a translation better than this, nor a rotation better
	 * than the angle below; a few dozen inliers must not outweigh the rest of
	 * the graph. */
	double loop_min_sigma_m = 0.05;
	double loop_min_sigma_deg = 0.2;
	int max_iterations = 100;

	template <class V>
	void visitFields(V& v)
	{
		v.real("odometry_sigma_m", odometry_sigma_m, 1e-6, 100.0, "metres");
		v.real("odometry_sigma_per_m", odometry_sigma_per_m, 0.0, 10.0, "metres per metre travelled");
		v.real("odometry_sigma_deg", odometry_sigma_deg, 1e-6, 90.0, "degrees");
		v.real("odometry_sigma_deg_per_m", odometry_sigma_deg_per_m, 0.0, 90.0, "degrees per metre travelled");
		v.real("loop_min_sigma_m", loop_min_sigma_m, 1e-6, 100.0, "metres");
		v.real("loop_min_sigma_deg", loop_min_sigma_deg, 1e-6, 90.0, "degrees");
		v.integer("max_iterations", max_iterations, 1, 100000, "Levenberg-Marquardt iterations");
	}
};

}  // namespace placerec
