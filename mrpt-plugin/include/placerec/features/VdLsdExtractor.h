/* Multi-sensor place recognition (placerec). */
#pragma once

#include <placerec/features/LocalShape.h>
#include <placerec/features/VdLsdOptions.h>

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

namespace placerec
{
/** VD-LSD features of one scan: salient points and their descriptors. */
struct VdLsdFeatures
{
	std::vector<Eigen::Vector3f> positions;	 ///< salient points, scan frame
	std::vector<LocalShape> shapes;			 ///< their local frames
	std::vector<float> saliency;
	/** One descriptor a row, L1-normalised histograms. */
	Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> descriptors;
	/** The same points' verification descriptors (VdLsdOptions::
	 * verification_properties), rows as above; empty when they are the
	 * words' own or were not asked for (VdLsdDescriptors). */
	Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> verification_descriptors;

	size_t size() const { return positions.size(); }
};

/** Which descriptors an extraction makes: the words' alone (vocabulary
 * training, appearance vectors) or the verification's besides. */
enum class VdLsdDescriptors
{
	Words,
	WordsAndVerification,
};

/** Variable-Dimensional Local Shape Descriptors (Taati, Bondy, Jasiobedzki
 * and Greenspan; the paper's section III-A).
 *
 * For each point, the principal component space of its neighbourhood within
 * `support_radius_m` (LocalShape). For a salient point p and each neighbour
 * n with a valid shape, 22 properties, all in [0, 1]:
 * - 7 positional: with (u, v, w) = R_p^T (x_n - x_p) / radius, the norms of
 *   every non-empty subset of the coordinates: pos_x |u|, pos_y |v|,
 *   pos_z |w|, pos_xy, pos_xz, pos_yz, pos_xyz;
 * - 9 rotational: the direction cosines |R_p^T R_n| (rot_11 .. rot_33);
 * - 6 dispersion: the neighbour's eigenvalues over their sum (disp_l1,
 *   disp_l2, disp_l3) and their ratios (disp_l2_l1, disp_l3_l1, disp_l3_l2).
 * The descriptor is the joint histogram of the chosen properties, `bins`
 * uniform bins each over [0, 1], normalised to sum 1 (an empty
 * neighbourhood gives the uniform histogram). Absolute values make every
 * property independent of the axes' signs, and the local coordinates of a
 * rigid motion of the scan are the same: the descriptors are invariant.
 * On request (VdLsdDescriptors), a second joint histogram of other
 * properties (verification_properties) from the same neighbours.
 *
 * Salient points: valid shapes with lambda3 / lambda2 >= min_saliency (not
 * planar: the ground and flat walls drop out, as in the paper), kept when
 * no point within nms_radius_m is more salient, at most max_points, the
 * most salient first.
 *
 * Neighbourhoods come from a k-d tree (nanoflann) over the voxel-thinned
 * scan, for organised (ring / azimuth) scans too: a search by the sensor's
 * angular structure has to visit every cell a ball can reach, asin(r /
 * range) each way, and was measured 1.3 - 2x slower at VD-LSD's radii
 * (tests/bench/NeighbourhoodBench.cpp). */
class VdLsdExtractor
{
   public:
	/** Throws std::invalid_argument for an unknown property name (listing
	 * the valid ones), none, or a descriptor longer than 2^20. */
	explicit VdLsdExtractor(const VdLsdOptions& options);

	/** Non-finite points are ignored; an empty scan gives no features. */
	VdLsdFeatures extract(
		const std::vector<Eigen::Vector3f>& points, VdLsdDescriptors wanted = VdLsdDescriptors::Words) const;

	size_t descriptorLength() const { return m_words.length; }
	/** The verification descriptor's length (the words' when it is theirs). */
	size_t verificationDescriptorLength() const
	{
		return m_verification ? m_verification->length : m_words.length;
	}
	const VdLsdOptions& options() const { return m_options; }
	static const std::vector<std::string>& propertyNames();

   private:
	/** A joint histogram: which properties, how many bins each. */
	struct HistogramLayout
	{
		std::vector<int> properties;  ///< indices into propertyNames()
		int bins = 0;
		size_t length = 0;
		size_t binOf(const float props[22]) const;
	};
	static HistogramLayout layoutOf(const std::string& properties, int bins);

	VdLsdOptions m_options;
	HistogramLayout m_words;
	std::optional<HistogramLayout> m_verification;
};

/** The scan thinned to the centroid of the points in each voxel. */
std::vector<Eigen::Vector3f> voxelThin(const std::vector<Eigen::Vector3f>& points, double voxel_size_m);

}  // namespace placerec
