/* Multi-sensor place recognition (placerec). */
#include <mrpt/poses/CPose3D.h>
#include <placerec/bow/StreamWords.h>
#include <placerec/features/SiftExtractor.h>
#include <placerec/features/StereoMatcher.h>
#include <placerec/features/VdLsdExtractor.h>

#include <future>
#include <stdexcept>

namespace placerec
{
namespace
{
/** VD-LSD of the sweep and its local map (LidarCloud::neighbour_points_sensor). */
VdLsdFeatures describe(const VdLsdExtractor& x, const LidarCloud& cloud, VdLsdDescriptors wanted)
{
	if (cloud.neighbour_points_sensor.empty()) return x.extract(cloud.points_sensor, wanted);
	std::vector<Eigen::Vector3f> map;
	map.reserve(cloud.points_sensor.size() + cloud.neighbour_points_sensor.size());
	map.insert(map.end(), cloud.points_sensor.begin(), cloud.points_sensor.end());
	map.insert(map.end(), cloud.neighbour_points_sensor.begin(), cloud.neighbour_points_sensor.end());
	return x.extract(map, wanted);
}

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
		return describe(m_x, *f.lidar, VdLsdDescriptors::Words).descriptors;
	}
	std::optional<StreamFrameFeatures> extract(const SensorFrame& f) const override
	{
		if (!f.lidar) return std::nullopt;
		VdLsdFeatures v = describe(m_x, *f.lidar, VdLsdDescriptors::WordsAndVerification);
		StreamFrameFeatures out;
		// Verification matches the points by the words' descriptor and by
		// its own finer one (VdLsdOptions::verification_properties).
		out.located.descriptors = v.descriptors;
		out.located.second_descriptors = std::move(v.verification_descriptors);
		out.descriptors = std::move(v.descriptors);
		// Salient points into the vehicle frame, where T_match_query lives.
		const mrpt::poses::CPose3D sensor(f.lidar->sensor_pose_on_vehicle);
		out.located.positions.reserve(v.positions.size());
		for (const auto& p : v.positions)
		{
			double x, y, z;
			sensor.composePoint(p.x(), p.y(), p.z(), x, y, z);
			out.located.positions.emplace_back(float(x), float(y), float(z));
		}
		return out;
	}

   private:
	VdLsdExtractor m_x;
};

class VideoFeatures : public StreamFeatures
{
   public:
	explicit VideoFeatures(const SiftOptions& o) : m_options(o), m_x(o) {}
	std::string stream() const override { return "video"; }
	std::string descriptorKind() const override { return "sift"; }
	int descriptorLength() const override { return 128; }
	std::optional<DescriptorMatrix> descriptors(const SensorFrame& f) const override
	{
		if (!f.stereo) return std::nullopt;
		return m_x.extract(f.stereo->left).descriptors;
	}
	PinholeCamera cameraOf(const StereoPair& pair) const
	{
		PinholeCamera c;
		c.pixel_sigma_px = m_options.keypoint_sigma_px;
		c.fx = pair.fx;
		c.fy = pair.fy;
		c.cx = pair.cx;
		c.cy = pair.cy;
		c.T_vehicle_camera = mrpt::poses::CPose3D(pair.left_camera_pose_on_vehicle).getHomogeneousMatrixVal<mrpt::math::CMatrixDouble44>().asEigen();
		return c;
	}
	std::optional<StreamFrameFeatures> extract(const SensorFrame& f) const override
	{
		if (!f.stereo) return std::nullopt;
		// The two images on two threads: SIFT of one image is the largest
		// single cost of a frame, and the lidar stream is shorter.
		auto right_future = std::async(std::launch::async, [&] { return m_x.extract(f.stereo->right); });
		SiftFeatures left = m_x.extract(f.stereo->left);
		const SiftFeatures right = right_future.get();
		const auto points = matchStereo(*f.stereo, left, right, m_options);
		StreamFrameFeatures out;
		// Verification uses the points whose depth is known well enough
		// (SiftOptions::max_depth_sigma_m); the words use every feature.
		std::vector<size_t> usable;
		const double max_variance = m_options.max_depth_sigma_m * m_options.max_depth_sigma_m;
		for (size_t k = 0; k < points.size(); k++)
			if (points[k].covariance_vehicle.trace() <= max_variance) usable.push_back(k);
		out.located.descriptors.resize(Eigen::Index(usable.size()), left.descriptors.cols());
		for (size_t r = 0; r < usable.size(); r++)
		{
			const StereoPoint& p = points[usable[r]];
			out.located.descriptors.row(Eigen::Index(r)) = left.descriptors.row(Eigen::Index(p.left_index));
			out.located.positions.push_back(p.point_vehicle);
			out.located.covariances.push_back(p.covariance_vehicle);
			const cv::Point2f& px = left.keypoints[p.left_index].pt;
			out.located.pixels.emplace_back(px.x, px.y);
		}
		out.located.camera = cameraOf(*f.stereo);
		std::vector<char> located(left.size(), 0);
		for (size_t k : usable) located[points[k].left_index] = 1;
		const size_t image_only = left.size() - usable.size();
		out.located.image_only_descriptors.resize(Eigen::Index(image_only), left.descriptors.cols());
		out.located.image_only_pixels.reserve(image_only);
		for (size_t i = 0, r = 0; i < left.size(); i++)
		{
			if (located[i]) continue;
			out.located.image_only_descriptors.row(Eigen::Index(r++)) =
				left.descriptors.row(Eigen::Index(i)).cwiseMax(0.f).cwiseMin(255.f).cast<uint8_t>();
			out.located.image_only_pixels.emplace_back(left.keypoints[i].pt.x, left.keypoints[i].pt.y);
		}
		out.descriptors = std::move(left.descriptors);
		return out;
	}

   private:
	SiftOptions m_options;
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
		m_tree = std::make_unique<VocabularyTree>(
			m_vocabulary, quantisation.tree_branching, quantisation.tree_leaf_size, quantisation.tree_leaves_checked);
}

std::optional<WordIds> StreamWords::appearance(const SensorFrame& frame) const
{
	const auto d = m_features->descriptors(frame);
	if (!d) return std::nullopt;
	return words(*d);
}

WordIds StreamWords::words(const DescriptorMatrix& descriptors) const
{
	return m_tree ? m_tree->appearance(descriptors) : m_vocabulary.appearance(descriptors);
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
