/* Multi-sensor place recognition (placerec). */
#pragma once

#include <placerec/fabmap/FabMapTrainingOptions.h>

#include <iosfwd>
#include <string>
#include <vector>

namespace placerec
{
/** placerec-train fabmap: learns one stream's FAB-MAP model (Chow-Liu tree
 * and new-place samples) from the appearance vectors that training rawlogs
 * carry as CObservationAppearance records, and writes the model file.
 *
 * The records' vocabulary (id and size) must be the same throughout; a
 * record with a word outside its vocabulary, no record of the stream, or a
 * mixed vocabulary is an InputError naming the rawlog. */
class TrainApp
{
   public:
	/** Returns false (after printing usage) for --help. */
	bool initialize(const std::vector<std::string>& args, std::ostream& out);
	int run(std::ostream& out);

   private:
	std::vector<std::string> m_rawlogs;
	std::string m_stream, m_out, m_config;
	bool m_quiet = false;
	FabMapTrainingOptions m_options;
};

}  // namespace placerec
