/* Multi-sensor place recognition (placerec). */
#include <placerec/fabmap/FabMapModel.h>
#include <placerec/io/AtomicFile.h>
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

/** FNV-1a, 64 bit: detects corruption, not tampering. */
uint64_t checksum(const std::string& bytes)
{
	uint64_t h = 1469598103934665603ull;
	for (unsigned char c : bytes) h = (h ^ c) * 1099511628211ull;
	return h;
}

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
		std::memcpy(v.data(), m_in.data() + m_pos, n * sizeof(T));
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

	AtomicOutputFile out(path);
	{
		std::ofstream f(out.temporaryPath(), std::ios::binary);
		f.write(kMagic, sizeof(kMagic));
		f.write(reinterpret_cast<const char*>(&kVersion), sizeof(kVersion));
		const uint64_t sum = checksum(w.bytes()), size = w.bytes().size();
		f.write(reinterpret_cast<const char*>(&size), sizeof(size));
		f.write(reinterpret_cast<const char*>(&sum), sizeof(sum));
		f.write(w.bytes().data(), std::streamsize(w.bytes().size()));
		if (!f) throw std::runtime_error(path + ": write failed");
	}
	out.commit();
}

FabMapModel loadFabMapModel(const std::string& path)
{
	std::ifstream f(path, std::ios::binary);
	if (!f) throw InputError(path, "cannot open the FAB-MAP model file");
	std::stringstream ss;
	ss << f.rdbuf();
	const std::string all = ss.str();
	constexpr size_t kHeader = sizeof(kMagic) + sizeof(uint32_t) + 2 * sizeof(uint64_t);
	if (all.size() < kHeader || std::memcmp(all.data(), kMagic, sizeof(kMagic)) != 0)
		throw InputError(path, "not a placerec FAB-MAP model file");
	uint32_t version;
	uint64_t size, sum;
	std::memcpy(&version, all.data() + 8, 4);
	std::memcpy(&size, all.data() + 12, 8);
	std::memcpy(&sum, all.data() + 20, 8);
	if (version != kVersion)
		throw InputError(
			path, "FAB-MAP model format version " + std::to_string(version) + ", this build reads version " +
					  std::to_string(kVersion));
	const std::string payload = all.substr(kHeader);
	if (payload.size() != size) throw InputError(path, "FAB-MAP model file is truncated");
	if (checksum(payload) != sum) throw InputError(path, "FAB-MAP model file is corrupt (checksum mismatch)");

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
