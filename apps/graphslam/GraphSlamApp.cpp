/* Multi-sensor place recognition (placerec). */
#include "GraphSlamApp.h"

#include <mrpt/graphslam/CGraphSlamEngine.h>
#include <mrpt/graphslam/GSO/CLevMarqGSO.h>
#include <mrpt/graphslam/NRD/CFixedIntervalsNRD.h>
#include <mrpt/opengl/CDisk.h>
#include <mrpt/opengl/CSphere.h>
#include <mrpt/system/filesystem.h>
#include <placerec/app/CommandLine.h>
#include <placerec/app/ProgressBar.h>
#include <placerec/io/AtomicFile.h>
#include <placerec/io/InputError.h>
#include <placerec/io/RawlogReader.h>
#include <placerec/slam/PlaceRecognitionERD.h>

#include <ostream>

namespace placerec
{
using Graph = mrpt::graphs::CNetworkOfPoses3DInf;

namespace
{
const char* kUsage =
	"usage: placerec-graphslam --ini ENGINE.ini --rawlog DRIVE.rawlog [--out GRAPH.graph]\n"
	"                          [--node-reg NAME] [--edge-reg NAME] [--optimizer NAME] [--list] [--quiet]\n"
	"  MRPT's CGraphSlamEngine (3-D graph) over an observation-only rawlog, loops closed by\n"
	"  the project's place recogniser. ENGINE.ini: the engine's sections as MRPT's graph-slam\n"
	"  reads them ([NodeRegistrationDeciderParameters], [OptimizerParameters], ...) and\n"
	"  [PlaceRecognitionERD] model = MODEL.ini, placerec_config = placerec.ini.\n"
	"  defaults: --node-reg CFixedIntervalsNRD --edge-reg PlaceRecognitionERD --optimizer CLevMarqGSO\n"
	"  --list    the deciders and optimisers available for 3-D graphs\n";
}  // namespace

void PlaceRecUserOptionsChecker::_createDeciderOptimizerMappings()
{
	node_regs_map["CFixedIntervalsNRD"] =
		&createNodeRegistrationDecider<mrpt::graphslam::deciders::CFixedIntervalsNRD<Graph>>;
	edge_regs_map["PlaceRecognitionERD"] = &createEdgeRegistrationDecider<PlaceRecognitionERD>;
}

void PlaceRecUserOptionsChecker::populateDeciderOptimizerProperties()
{
	TUserOptionsChecker::populateDeciderOptimizerProperties();
	// MRPT describes CFixedIntervalsNRD as 3-D capable already; only its
	// mapping was missing.
	auto* erd = new mrpt::graphslam::apps::TRegistrationDeciderProps;
	erd->name = "PlaceRecognitionERD";
	erd->description =
		"loop closures from multi-sensor place recognition: VD-LSD and SIFT bags of words, FAB-MAP, "
		"geometric verification, ICP of the scans";
	erd->type = "Edge";
	erd->rawlog_format = "Observation-only";
	erd->observations_used.push_back("CObservationVelodyneScan / CObservationRotatingScan / CObservationPointCloud");
	erd->observations_used.push_back("CObservationStereoImages");
	erd->observations_used.push_back("CObservationOdometry");
	erd->is_slam_2d = false;
	erd->is_slam_3d = true;
	regs_descriptions.push_back(erd);
}

bool GraphSlamApp::initialize(const std::vector<std::string>& args, std::ostream& out)
{
	const CommandLine cl(args, {"ini", "rawlog", "out", "node-reg", "edge-reg", "optimizer"}, {"help", "list", "quiet"});
	if (cl.has("help"))
	{
		out << kUsage;
		return false;
	}
	if (cl.has("list"))
	{
		PlaceRecUserOptionsChecker checker;
		checker.createDeciderOptimizerMappings();
		checker.populateDeciderOptimizerProperties();
		for (const char* kind : {"node", "edge"})
		{
			out << kind << " registration deciders (3-D):";
			for (const auto* d : checker.regs_descriptions)
				if (mrpt::system::strCmpI(d->type, kind) && d->is_slam_3d) out << " " << d->name;
			out << "\n";
		}
		out << "optimizers:";
		for (const auto& [name, make] : checker.optimizers_map) out << " " << name;
		out << "\n";
		return false;
	}
	if (!cl.positional().empty()) throw UsageError("unexpected argument '" + cl.positional()[0] + "'");
	m_ini = cl.required("ini");
	m_rawlog = cl.required("rawlog");
	m_out = cl.get("out", "graphslam.graph");
	m_nrd = cl.get("node-reg", "CFixedIntervalsNRD");
	m_erd = cl.get("edge-reg", "PlaceRecognitionERD");
	m_gso = cl.get("optimizer", "CLevMarqGSO");
	m_quiet = cl.has("quiet");
	return true;
}

int GraphSlamApp::run(std::ostream& out)
{
	for (const auto& [path, what] : {std::pair{m_ini, "engine configuration"}, std::pair{m_rawlog, "rawlog"}})
		if (!mrpt::system::fileExists(path)) throw InputError(path, std::string(what) + " does not exist");
	PlaceRecUserOptionsChecker checker;
	checker.createDeciderOptimizerMappings();
	for (const auto& [name, known] :
		 {std::pair{m_nrd, checker.node_regs_map.count(m_nrd) > 0}, std::pair{m_erd, checker.edge_regs_map.count(m_erd) > 0},
		  std::pair{m_gso, checker.optimizers_map.count(m_gso) > 0}})
		if (!known) throw UsageError("no 3-D decider or optimizer named '" + name + "' (see --list)");
	auto* nrd = checker.node_regs_map[m_nrd]();
	auto* erd = checker.edge_regs_map[m_erd]();
	auto* gso = checker.optimizers_map[m_gso]();
	// The engine owns the three and deletes them.
	mrpt::graphslam::CGraphSlamEngine<Graph> engine(m_ini, m_rawlog, "", nullptr, nrd, erd, gso);
	RawlogReader reader(m_rawlog);
	ProgressBar progress("placerec-graphslam: " + m_rawlog);
	RawlogItem item;
	size_t entry = 0;
	while (reader.next(item))
	{
		if (!item.observation)
			throw InputError(m_rawlog, "entry " + std::to_string(item.entry_index) +
										   ": an action / sensory-frame record; this tool reads observation-only rawlogs");
		auto obs = item.observation;
		if (!engine.execGraphSlamStep(obs, entry)) break;
		entry++;
		if (!m_quiet) progress.update(reader.progress());
	}
	if (!m_quiet) progress.finish();
	const auto* place = dynamic_cast<const PlaceRecognitionERD*>(erd);
	m_loops = place ? place->loopsRegistered() : 0;
	AtomicOutputFile file(m_out);
	engine.getGraph().saveToTextFile(file.temporaryPath());
	file.commit();
	out << "placerec-graphslam: " << engine.getGraph().nodeCount() << " nodes, " << engine.getGraph().edgeCount()
		<< " edges";
	if (place) out << ", " << place->framesProcessed() << " frames, " << m_loops << " loops closed by " << m_erd;
	out << "\n  wrote " << m_out << "\n";
	return 0;
}

}  // namespace placerec
