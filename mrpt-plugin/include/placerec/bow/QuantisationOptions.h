/* Multi-sensor place recognition (placerec). */
#pragma once

#include <placerec/config/OptionsBase.h>

namespace placerec
{
/** How descriptors become words (StreamWords.h). */
struct QuantisationOptions : public OptionsBase<QuantisationOptions>
{
	static constexpr const char* kSection = "quantisation";

	/** "exact": the nearest word by matrix products; "tree": the vocabulary
	 * tree (VocabularyTree.h), approximate and much faster. */
	std::string method = "exact";
	int tree_branching = 16;
	int tree_leaf_size = 48;
	/** Leaves searched best bin first (VocabularyTree.h). */
	int tree_leaves_checked = 4;

	template <class V>
	void visitFields(V& v)
	{
		v.choice("method", method, {"exact", "tree"}, "nearest word: exact or vocabulary tree");
		v.integer("tree_branching", tree_branching, 2, 1000, "children a tree node");
		v.integer("tree_leaf_size", tree_leaf_size, 1, 100000, "words a leaf at most");
		v.integer("tree_leaves_checked", tree_leaves_checked, 1, 100000, "leaves searched a descriptor");
	}
};

}  // namespace placerec
