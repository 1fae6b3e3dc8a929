/* Multi-sensor place recognition (placerec). */
#include <placerec/fabmap/AppearanceVector.h>

#include <algorithm>
#include <stdexcept>
#include <string>

namespace placerec
{
void checkAppearanceVector(const WordIds& z, uint32_t vocabulary_size)
{
	for (size_t i = 0; i < z.size(); i++)
	{
		if (z[i] >= vocabulary_size)
			throw std::invalid_argument(
				"appearance vector has word id " + std::to_string(z[i]) +
				", outside the vocabulary of " + std::to_string(vocabulary_size) + " words");
		if (i > 0 && z[i] <= z[i - 1])
			throw std::invalid_argument("appearance vector word ids are not strictly increasing");
	}
}

void normaliseAppearanceVector(WordIds& z)
{
	std::sort(z.begin(), z.end());
	z.erase(std::unique(z.begin(), z.end()), z.end());
}

double jaccardSimilarity(const WordIds& a, const WordIds& b)
{
	if (a.empty() && b.empty()) return 1.0;
	size_t i = 0, j = 0, common = 0;
	while (i < a.size() && j < b.size())
	{
		if (a[i] == b[j])
		{
			common++;
			i++;
			j++;
		}
		else if (a[i] < b[j])
			i++;
		else
			j++;
	}
	return double(common) / double(a.size() + b.size() - common);
}

}  // namespace placerec
