/* Multi-sensor place recognition (placerec). */
#include <placerec/bow/StreamWords.h>
#include <placerec/features/SiftExtractor.h>
#include <placerec/features/VdLsdExtractor.h>

#include <stdexcept>

namespace placerec
{
namespace
{
class LidarFeatures : public StreamFeatures
{
   public:
	explicit LidarFeatures(const VdLsdOptions& o) : m_x(o) {}
	std::string stream() const override { return "lidar"; }
	std::string descriptorKind() const override { return "vdlsd"; }
	int descriptorLength() const override { return int(m_x.descriptorLength()); }
	std::optional<DescriptorMatrix> descriptors(const SensorFrame& f) const override
	{
		if (!f.lidar) return std::nullopt;
		return m_x.extract(f.lidar->points_sensor).descriptors;
	}

   private:
	VdLsdExtractor m_x;
};

class VideoFeatures : public StreamFeatures
{
   public:
	explicit VideoFeatures(const SiftOptions& o) : m_x(o) {}
	std::string stream() const override { return "video"; }
	std::string descriptorKind() const override { return "sift"; }
	int descriptorLength() const override { return 128; }
	std::optional<DescriptorMatrix> descriptors(const SensorFrame& f) const override
	{
		if (!f.stereo) return std::nullopt;
		return m_x.extract(f.stereo->left).descriptors;
	}

   private:
	SiftExtractor m_x;
};
}  // namespace

std::unique_ptr<StreamFeatures> makeStreamFeatures(
	const std::string& stream, const VdLsdOptions& vdlsd, const SiftOptions& sift)
{
	if (stream == "lidar") return std::make_unique<LidarFeatures>(vdlsd);
	if (stream == "video") return std::make_unique<VideoFeatures>(sift);
	throw std::invalid_argument("unknown stream '" + stream + "' (video, lidar)");
}

StreamWords::StreamWords(
	std::unique_ptr<StreamFeatures> features, Vocabulary vocabulary, const QuantisationOptions& quantisation)
	: m_features(std::move(features)), m_vocabulary(std::move(vocabulary))
{
	if (m_vocabulary.kind() != m_features->descriptorKind() ||
		m_vocabulary.descriptorLength() != m_features->descriptorLength())
		throw std::invalid_argument(
			"the " + m_features->stream() + " vocabulary holds '" + m_vocabulary.kind() + "' descriptors of length " +
			std::to_string(m_vocabulary.descriptorLength()) + ", the stream gives '" + m_features->descriptorKind() +
			"' of length " + std::to_string(m_features->descriptorLength()));
	if (quantisation.method == "tree")
		m_tree = std::make_unique<VocabularyTree>(m_vocabulary, quantisation.tree_branching, quantisation.tree_leaf_size);
}

std::optional<WordIds> StreamWords::appearance(const SensorFrame& frame) const
{
	const auto d = m_features->descriptors(frame);
	if (!d) return std::nullopt;
	return m_tree ? m_tree->appearance(*d) : m_vocabulary.appearance(*d);
}

std::unique_ptr<StreamWords> loadStreamWords(
	const std::string& stream, const std::string& vocabulary_path, const VdLsdOptions& vdlsd,
	const SiftOptions& sift, const QuantisationOptions& quantisation)
{
	auto features = makeStreamFeatures(stream, vdlsd, sift);
	Vocabulary vocabulary = loadVocabulary(vocabulary_path, features->descriptorKind(), features->descriptorLength());
	return std::make_unique<StreamWords>(std::move(features), std::move(vocabulary), quantisation);
}

}  // namespace placerec
