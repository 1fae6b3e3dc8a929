/* Multi-sensor place recognition (placerec). */
#include <placerec/bow/Vocabulary.h>
#include <placerec/io/ChecksummedFile.h>
#include <placerec/io/InputError.h>

#include "NearestCentre.h"

#include <algorithm>
#include <cstring>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>
#include <stdexcept>

namespace placerec
{
namespace
{
std::string hex(uint64_t v)
{
	char buf[24];
	std::snprintf(buf, sizeof(buf), "%016llx", static_cast<unsigned long long>(v));
	return buf;
}

}  // namespace

Vocabulary::Vocabulary(DescriptorMatrix centres, std::string kind)
	: m_centres(std::move(centres)), m_kind(std::move(kind))
{
	m_centre_norms = m_centres.rowwise().squaredNorm();
	m_packed = std::make_shared<const detail::PackedCentres>(detail::packCentres(m_centres));
	uint64_t h = fnv1a64(m_kind.data(), m_kind.size());
	h = fnv1a64(m_centres.data(), size_t(m_centres.size()) * sizeof(float), h);
	m_id = m_kind + ":" + hex(h);
}

std::vector<uint32_t> Vocabulary::quantise(const DescriptorMatrix& descriptors) const
{
	if (descriptors.rows() > 0 && descriptors.cols() != m_centres.cols())
		throw std::invalid_argument(
			"descriptors of length " + std::to_string(descriptors.cols()) + " for a vocabulary of length " +
			std::to_string(m_centres.cols()));
	std::vector<uint32_t> words;
	static const detail::PackedCentres none;  // a default-constructed vocabulary
	detail::nearestCentres(descriptors, m_centres, m_centre_norms, m_packed ? *m_packed : none, words, nullptr);
	return words;
}

WordIds Vocabulary::appearance(const DescriptorMatrix& descriptors) const
{
	WordIds z = quantise(descriptors);
	normaliseAppearanceVector(z);
	return z;
}

DescriptorMatrix kMeans(const DescriptorMatrix& data, uint32_t k, int max_iterations, double tolerance, uint64_t seed)
{
	const Eigen::Index n = data.rows(), d = data.cols();
	if (k == 0) throw std::invalid_argument("k-means needs k > 0");
	if (n < Eigen::Index(k))
		throw std::invalid_argument(
			"k-means of " + std::to_string(n) + " descriptors into " + std::to_string(k) + " words");
	if (!data.allFinite()) throw std::invalid_argument("k-means training data holds non-finite descriptors");
	std::mt19937_64 rng(seed);

	// k-means++ seeding on a subsample.
	std::vector<Eigen::Index> sample(static_cast<size_t>(n));
	for (Eigen::Index i = 0; i < n; i++) sample[size_t(i)] = i;
	std::shuffle(sample.begin(), sample.end(), rng);
	sample.resize(std::min<size_t>(size_t(n), std::max<size_t>(20000, 2 * size_t(k))));
	DescriptorMatrix centres(k, d);
	std::vector<double> d2(sample.size(), std::numeric_limits<double>::infinity());
	size_t chosen = std::uniform_int_distribution<size_t>(0, sample.size() - 1)(rng);
	for (uint32_t c = 0; c < k; c++)
	{
		centres.row(c) = data.row(sample[chosen]);
		// Distances on all cores; their sum in one order, so that the
		// vocabulary does not depend on the number of cores.
#pragma omp parallel for schedule(static)
		for (size_t i = 0; i < sample.size(); i++)
			d2[i] = std::min(d2[i], double((data.row(sample[i]) - centres.row(c)).squaredNorm()));
		double total = 0;
		for (double v : d2) total += v;
		if (c + 1 == k) break;
		if (total <= 0)
		{
			chosen = std::uniform_int_distribution<size_t>(0, sample.size() - 1)(rng);
			continue;
		}
		double pick = std::uniform_real_distribution<double>(0, total)(rng);
		chosen = sample.size() - 1;
		for (size_t i = 0; i < sample.size(); i++)
			if ((pick -= d2[i]) <= 0)
			{
				chosen = i;
				break;
			}
	}

	// Lloyd iterations.
	std::vector<uint32_t> word, previous;
	std::vector<float> dist2;
	for (int it = 0; it < max_iterations; it++)
	{
		const Eigen::VectorXf norms = centres.rowwise().squaredNorm();
		detail::nearestCentres(data, centres, norms, detail::packCentres(centres), word, &dist2);
		size_t changed = previous.empty() ? size_t(n) : 0;
		if (!previous.empty())
			for (size_t i = 0; i < word.size(); i++) changed += word[i] != previous[i];
		previous = word;

		Eigen::MatrixXd sums = Eigen::MatrixXd::Zero(k, d);
		std::vector<size_t> counts(k, 0);
		for (Eigen::Index i = 0; i < n; i++)
		{
			sums.row(word[size_t(i)]) += data.row(i).cast<double>();
			counts[word[size_t(i)]]++;
		}
		for (uint32_t c = 0; c < k; c++)
		{
			if (counts[c] > 0)
			{
				centres.row(c) = (sums.row(c) / double(counts[c])).cast<float>();
				continue;
			}
			// Empty cluster: the point farthest from its centre starts it.
			const auto far = std::max_element(dist2.begin(), dist2.end()) - dist2.begin();
			centres.row(c) = data.row(far);
			dist2[size_t(far)] = 0;
		}
		if (double(changed) < tolerance * double(n)) break;
	}
	return centres;
}

namespace
{
constexpr char kMagic[8] = {'P', 'L', 'R', 'C', 'V', 'O', 'C', 'B'};
constexpr uint32_t kVersion = 1;
}  // namespace

void saveVocabulary(const std::string& path, const Vocabulary& v)
{
	std::string payload;
	auto put = [&](const void* p, size_t n) { payload.append(static_cast<const char*>(p), n); };
	const uint64_t kind_len = v.kind().size();
	put(&kind_len, 8);
	put(v.kind().data(), v.kind().size());
	const uint32_t k = v.size(), len = uint32_t(v.descriptorLength());
	put(&k, 4);
	put(&len, 4);
	put(v.centres().data(), size_t(v.centres().size()) * sizeof(float));

	writeChecksummedFile(path, kMagic, kVersion, payload);
}

Vocabulary loadVocabulary(const std::string& path, const std::string& expected_kind, int expected_length)
{
	const std::string all = readChecksummedFile(path, kMagic, kVersion, "vocabulary");
	size_t pos = 0;
	auto get = [&](void* p, size_t n) {
		if (all.size() - pos < n) throw InputError(path, "vocabulary file is truncated");
		// An empty destination's data() may be null, which memcpy must not
		// get even for no bytes (found by fuzzing).
		if (n > 0) std::memcpy(p, all.data() + pos, n);
		pos += n;
	};
	uint64_t kind_len;
	get(&kind_len, 8);
	if (kind_len > 256) throw InputError(path, "vocabulary file is corrupt (descriptor kind)");
	std::string kind(kind_len, '\0');
	get(kind.data(), kind_len);
	uint32_t k, len;
	get(&k, 4);
	get(&len, 4);
	if (k == 0 || len == 0)
		throw InputError(path, "vocabulary file holds no words (" + std::to_string(k) + " centres of length " +
								   std::to_string(len) + ")");
	if (uint64_t(k) * len * sizeof(float) != all.size() - pos)
		throw InputError(path, "vocabulary file is truncated (centres)");
	DescriptorMatrix centres(k, len);
	get(centres.data(), size_t(k) * len * sizeof(float));
	if (!expected_kind.empty() && kind != expected_kind)
		throw InputError(path, "vocabulary of '" + kind + "' descriptors, expected '" + expected_kind + "'");
	if (expected_length > 0 && int(len) != expected_length)
		throw InputError(
			path, "vocabulary trained for descriptor length " + std::to_string(len) + ", expected " +
					  std::to_string(expected_length));
	return Vocabulary(std::move(centres), kind);
}

}  // namespace placerec
