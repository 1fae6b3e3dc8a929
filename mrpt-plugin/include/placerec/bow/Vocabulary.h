/* Multi-sensor place recognition (placerec). */
#pragma once

#include <placerec/fabmap/AppearanceVector.h>

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace placerec
{
namespace detail
{
struct PackedCentres;
}

/** Descriptors, one a row (SIFT: 128 columns, VD-LSD: 64 by default). */
using DescriptorMatrix = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/** A bag-of-words vocabulary: k word centres in descriptor space, trained by
 * k-means (the paper's section III). Quantisation is exact: each descriptor
 * goes to its nearest centre, found with matrix products,
 * |x - c|^2 = |x|^2 - 2 x.c + |c|^2, on all cores: an AVX2 + FMA kernel
 * where the CPU has it (chosen at run time), else Eigen's products
 * (Debian's OpenCV links a slow reference BLAS). */
class Vocabulary
{
   public:
	Vocabulary() = default;
	/** `kind` names the descriptor ("sift", "vdlsd"), checked on load. */
	Vocabulary(DescriptorMatrix centres, std::string kind);

	uint32_t size() const { return uint32_t(m_centres.rows()); }
	int descriptorLength() const { return int(m_centres.cols()); }
	const std::string& kind() const { return m_kind; }
	const DescriptorMatrix& centres() const { return m_centres; }
	/** A checksum of the centres: what appearance vectors and FAB-MAP models
	 * quote to say which vocabulary their word ids refer to. */
	const std::string& id() const { return m_id; }

	/** The nearest word of each descriptor. Throws std::invalid_argument
	 * for descriptors of another length. */
	std::vector<uint32_t> quantise(const DescriptorMatrix& descriptors) const;
	/** The frame's appearance vector: the words present (sorted, unique). */
	WordIds appearance(const DescriptorMatrix& descriptors) const;

   private:
	DescriptorMatrix m_centres;
	Eigen::VectorXf m_centre_norms;	 ///< |c|^2
	std::shared_ptr<const detail::PackedCentres> m_packed;	///< the centres as the AVX2 kernel reads them
	std::string m_kind, m_id;
};

/** k-means with k-means++ seeding (on a subsample of at most 20 k points,
 * as full seeding costs k passes over the data) and Lloyd iterations until
 * fewer than `tolerance` of the points change word, or `max_iterations`. An
 * empty cluster is re-seeded with the point farthest from its centre.
 * Deterministic for a given seed. Throws std::invalid_argument when there
 * are fewer points than k, k is 0, or a descriptor is not finite. */
DescriptorMatrix kMeans(
	const DescriptorMatrix& data, uint32_t k, int max_iterations, double tolerance, uint64_t seed);

/** Versioned binary file with a checksum, written atomically. Loading
 * throws InputError naming the file when it is missing, truncated, corrupt,
 * of another format version, of another descriptor kind, or trained for
 * another descriptor length than `expected_length` (0: any). */
void saveVocabulary(const std::string& path, const Vocabulary& vocabulary);
Vocabulary loadVocabulary(const std::string& path, const std::string& expected_kind, int expected_length = 0);

}  // namespace placerec
