/* Multi-sensor place recognition (placerec). */
#pragma once

#include <mrpt/config/CConfigFile.h>
#include <mrpt/graphs/CNetworkOfPoses.h>

#include <ostream>
// MRPT 2.5's registry headers use CConfigFile and an unqualified endl
// without including or qualifying them (its own app has `using namespace
// std`); this header is only for the app and its test.
using std::endl;
#include <mrpt/graphslam/apps_related/TUserOptionsChecker.h>

#include <iosfwd>
#include <string>
#include <vector>

namespace placerec
{
/** MRPT's registry of graph-SLAM deciders and optimisers for 3-D graphs,
 * with what MRPT 2.5 leaves out of it: the mapping of its
 * CFixedIntervalsNRD (described as 3-D capable, and it is, from odometry)
 * and the project's loop closer, PlaceRecognitionERD. */
struct PlaceRecUserOptionsChecker : public mrpt::graphslam::apps::TUserOptionsChecker<mrpt::graphs::CNetworkOfPoses3DInf>
{
	void _createDeciderOptimizerMappings() override;
	void populateDeciderOptimizerProperties() override;
};

/** placerec-graphslam: MRPT's CGraphSlamEngine over a rawlog, 3-D, with the
 * deciders chosen by name from PlaceRecUserOptionsChecker (default: nodes
 * by CFixedIntervalsNRD, loops by PlaceRecognitionERD, CLevMarqGSO), and
 * the resulting graph written in MRPT's text format. */
class GraphSlamApp
{
   public:
	bool initialize(const std::vector<std::string>& args, std::ostream& out);
	int run(std::ostream& out);

	size_t loops() const { return m_loops; }

   private:
	std::string m_ini, m_rawlog, m_out, m_nrd, m_erd, m_gso;
	bool m_quiet = false;
	size_t m_loops = 0;
};

}  // namespace placerec
