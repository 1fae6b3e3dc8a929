/* Multi-sensor place recognition (placerec). */
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <memory>
#include <vector>

namespace placerec
{
struct ScanRegistrationParams
{
	int max_iterations = 30;
	/** Pairs farther apart than this are not used (metres); the limit
	 * shrinks to `final_distance_m` over the iterations, so a start a metre
	 * off still converges and the end uses close pairs only. */
	double start_distance_m = 1.5, final_distance_m = 0.4;
	/** While the pair limit shrinks (the first half of the iterations), only
	 * every coarse_stride-th query point of a cloud of 1,000 or more is
	 * paired: the pose is still metres off, and a sample finds the way as
	 * well as all points; the last half, which the result's pose, Hessian
	 * and residual come from, pairs every point. */
	int coarse_stride = 1;
	/** Neighbours for each match point's normal. */
	int normal_neighbours = 8;
	/** Query points higher than this in their vehicle frame are
	 * structure (walls, poles, trees) for ScanRegistrationResult's
	 * structure_overlap; the road below is the same everywhere. */
	double structure_height_m = 0.5;
	/** A structure point overlaps when a match point lies within
	 * final_distance_m, or within 1.5 of the lidar's sample spacing at its
	 * range (this angle, radians): the two scans sample a far tree or wall
	 * at spots that far apart (0: final_distance_m at every range). */
	double structure_spacing_rad = 0.0;
};

/** ScanRegistrationResult's overlaps of a query at one pose. */
struct ScanOverlap
{
	double overlap = 0, structure_overlap = 0;
};

struct ScanRegistrationResult
{
	bool converged = false;
	Eigen::Isometry3d T_match_query = Eigen::Isometry3d::Identity();
	/** At the end: query points with a match point within final_distance_m,
	 * as a fraction of the query points, and their RMS point-to-plane
	 * distance. */
	double overlap = 0, rms_m = 0;
	/** The overlap of the query's structure points alone, within the
	 * range-dependent distance of structure_spacing_rad. */
	double structure_overlap = 0;
	size_t pairs = 0;
	int iterations = 0;
	/** J^T J of the last iteration's point-to-plane residuals, for a
	 * perturbation exp(d) * T_match_query in the match frame, (translation,
	 * rotation vector) order: divided by the residual variance it is the
	 * information mrptLoopInformation() carries to MRPT's convention. */
	Eigen::Matrix<double, 6, 6> hessian = Eigen::Matrix<double, 6, 6>::Zero();
};

/** A match scan prepared for registration: its k-d tree and surface
 * normals, built once, so that several starts (ScanRefinement's slide
 * rivals) cost one ICP each. Keeps a reference to `match`, which must
 * outlive it. */
class PreparedScan
{
   public:
	PreparedScan(const std::vector<Eigen::Vector3f>& match, const ScanRegistrationParams& params = {});
	~PreparedScan();
	PreparedScan(const PreparedScan&) = delete;
	PreparedScan& operator=(const PreparedScan&) = delete;

	/** registerScans of `query` to this scan from `initial`, with
	 * `max_iterations` and `coarse_stride` instead of the parameters' when
	 * positive. */
	ScanRegistrationResult align(
		const std::vector<Eigen::Vector3f>& query, const Eigen::Isometry3d& initial, int max_iterations = 0,
		int coarse_stride = 0) const;
	/** How `query` moved by `T` overlaps this scan (no ICP). */
	ScanOverlap overlapAt(const std::vector<Eigen::Vector3f>& query, const Eigen::Isometry3d& T) const;
	/** The parameters it registers with. */
	const ScanRegistrationParams& params() const { return m_params; }

   private:
	struct Index;
	const std::vector<Eigen::Vector3f>& m_match;
	ScanRegistrationParams m_params;
	std::unique_ptr<Index> m_index;	 ///< null for a scan too small to register
};

/** Point-to-plane ICP (Chen and Medioni): aligns `query` to `match` (both
 * in their vehicle frames, ideally voxel-thinned) from `initial`, each
 * iteration pairing every query point with its nearest match point (k-d
 * tree) and solving the linearised 6-DOF least squares of the distances to
 * the match points' planes (normals from their neighbourhoods). Sliding
 * along a plane costs nothing, which is why it converges where
 * point-to-point ICP crawls on roads and walls. Deterministic. */
ScanRegistrationResult registerScans(
	const std::vector<Eigen::Vector3f>& query, const std::vector<Eigen::Vector3f>& match,
	const Eigen::Isometry3d& initial, const ScanRegistrationParams& params = {});

}  // namespace placerec
