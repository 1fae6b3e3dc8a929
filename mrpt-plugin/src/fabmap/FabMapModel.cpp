/* Multi-sensor place recognition (placerec). */
#include <placerec/fabmap/FabMapModel.h>
#include <placerec/io/ChecksummedFile.h>
#include <placerec/io/InputError.h>

#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace placerec
{
void FabMapModel::validate() const
{
	tree.validate();
	for (size_t i = 0; i < new_place_samples.size(); i++)
	{
		try
		{
			checkAppearanceVector(new_place_samples[i], vocabularySize());
		}
		catch (const std::invalid_argument& e)
		{
			throw std::invalid_argument("new-place sample " + std::to_string(i) + ": " + e.what());
		}
	}
}

FabMapModel learnFabMapModel(
	const std::vector<WordIds>& training, uint32_t vocabulary_size, double laplace_alpha,
	size_t max_samples, std::string vocabulary_id)
{
	FabMapModel m;
	m.vocabulary_id = std::move(vocabulary_id);
	m.tree = learnChowLiuTree(training, vocabulary_size, laplace_alpha);
	const size_t n = std::min(max_samples, training.size());
	for (size_t i = 0; i < n; i++) m.new_place_samples.push_back(training[i * training.size() / n]);
	return m;
}

namespace
{
constexpr char kMagic[8] = {'P', 'L', 'R', 'C', 'F', 'A', 'B', 'M'};
constexpr uint32_t kVersion = 1;

class Writer
{
   public:
	template <class T>
	void pod(const T& v)
	{
		m_out.append(reinterpret_cast<const char*>(&v), sizeof(T));
	}
	template <class T>
	void array(const std::vector<T>& v)
	{
		pod<uint64_t>(v.size());
		m_out.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
	}
	std::string& bytes() { return m_out; }

   private:
	std::string m_out;
};

class Reader
{
   public:
	Reader(const std::string& bytes, const std::string& path) : m_in(bytes), m_path(path) {}
	template <class T>
	T pod()
	{
		need(sizeof(T));
		T v;
		std::memcpy(&v, m_in.data() + m_pos, sizeof(T));
		m_pos += sizeof(T);
		return v;
	}
	template <class T>
	std::vector<T> array()
	{
		const uint64_t n = pod<uint64_t>();
		if (n > (m_in.size() - m_pos) / sizeof(T)) throw InputError(m_path, "FAB-MAP model file is truncated");
		std::vector<T> v(n);
		// An empty vector's data() may be null, which memcpy must not get
		// even for no bytes (found by fuzzing).
		if (n > 0) std::memcpy(v.data(), m_in.data() + m_pos, n * sizeof(T));
		m_pos += n * sizeof(T);
		return v;
	}
	bool atEnd() const { return m_pos == m_in.size(); }

   private:
	void need(size_t n)
	{
		if (m_in.size() - m_pos < n) throw InputError(m_path, "FAB-MAP model file is truncated");
	}
	const std::string& m_in;
	const std::string& m_path;
	size_t m_pos = 0;
};
}  // namespace

void saveFabMapModel(const std::string& path, const FabMapModel& model)
{
	model.validate();
	Writer w;
	w.array(std::vector<char>(model.vocabulary_id.begin(), model.vocabulary_id.end()));
	w.pod<uint32_t>(model.vocabularySize());
	w.pod<uint32_t>(model.tree.root);
	w.pod<uint32_t>(model.tree.training_frames);
	w.array(model.tree.parent);
	w.array(model.tree.p_present);
	w.array(model.tree.p_present_given_parent_absent);
	w.array(model.tree.p_present_given_parent_present);
	w.pod<uint64_t>(model.new_place_samples.size());
	for (const auto& s : model.new_place_samples) w.array(s);

	writeChecksummedFile(path, kMagic, kVersion, w.bytes());
}

FabMapModel loadFabMapModel(const std::string& path)
{
	const std::string payload = readChecksummedFile(path, kMagic, kVersion, "FAB-MAP model");
	Reader r(payload, path);
	FabMapModel m;
	const auto id = r.array<char>();
	m.vocabulary_id.assign(id.begin(), id.end());
	const uint32_t V = r.pod<uint32_t>();
	m.tree.root = r.pod<uint32_t>();
	m.tree.training_frames = r.pod<uint32_t>();
	m.tree.parent = r.array<int32_t>();
	m.tree.p_present = r.array<double>();
	m.tree.p_present_given_parent_absent = r.array<double>();
	m.tree.p_present_given_parent_present = r.array<double>();
	const uint64_t samples = r.pod<uint64_t>();
	for (uint64_t i = 0; i < samples; i++) m.new_place_samples.push_back(r.array<uint32_t>());
	if (!r.atEnd()) throw InputError(path, "FAB-MAP model file has trailing data");
	if (m.tree.vocabularySize() != V)
		throw InputError(
			path, "Chow-Liu tree has " + std::to_string(m.tree.vocabularySize()) + " words but the vocabulary has " +
					  std::to_string(V));
	try
	{
		m.validate();
	}
	catch (const std::invalid_argument& e)
	{
		throw InputError(path, e.what());
	}
	m.tree.buildChildren();
	return m;
}

}  // namespace placerec
