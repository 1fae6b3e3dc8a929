/* Multi-sensor place recognition (placerec). */
#pragma once

#include <Eigen/Core>
#include <vector>

namespace placerec
{
/** The principal component space of a point's neighbourhood: an orthonormal
 * frame and its eigenvalues (VD-LSD's local reference).
 *
 * axes.col(0..2) are the eigenvectors of the neighbourhood covariance for
 * lambda1 >= lambda2 >= lambda3. Sign rule (the paper is silent): each of
 * the first two axes points towards the side of the neighbourhood with the
 * larger third moment, sum ((p_i - c) . e)^3, which a rigid motion of the
 * cloud leaves unchanged; the third axis completes a right-handed frame.
 * Where a moment vanishes (a perfectly symmetric neighbourhood) the sign
 * is arbitrary, which is why the descriptor properties use absolute values
 * and never depend on the signs. */
struct LocalShape
{
	Eigen::Matrix3f axes = Eigen::Matrix3f::Identity();
	Eigen::Vector3f eigenvalues = Eigen::Vector3f::Zero();	///< descending
	bool valid = false;

	/** lambda3 / lambda2: ~0 on planes, larger at edges, corners, poles. */
	float saliency() const { return eigenvalues[1] > 0 ? eigenvalues[2] / eigenvalues[1] : 0.f; }
};

/** The local shape of the points `neighbours` (indices into `points`),
 * centred on their centroid; invalid with fewer than `min_neighbours`.
 * `orient`: apply the sign rule (a second pass over the neighbours); without
 * it the axes' signs are arbitrary, which is all the descriptor needs of a
 * neighbour's shape. */
LocalShape localShapeOf(
	const std::vector<Eigen::Vector3f>& points, const std::vector<uint32_t>& neighbours, size_t min_neighbours,
	bool orient = true);

}  // namespace placerec
