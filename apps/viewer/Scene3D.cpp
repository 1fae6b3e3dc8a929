/* Multi-sensor place recognition (placerec). */
#include "Scene3D.h"

#include <mrpt/opengl/CGridPlaneXY.h>
#include <mrpt/opengl/CPointCloudColoured.h>
#include <mrpt/opengl/CSetOfLines.h>

#include "PlotColour.h"

#include <algorithm>
#include <limits>

namespace placerec
{
namespace
{
mrpt::img::TColor colour(unsigned rgb) { return mrpt::img::TColor(uint8_t(rgb >> 16), uint8_t(rgb >> 8), uint8_t(rgb)); }
using namespace plot_colour;

mrpt::opengl::CSetOfLines::Ptr track(const Trajectory& t, unsigned rgb, const std::string& name)
{
	auto lines = mrpt::opengl::CSetOfLines::Create();
	lines->setName(name);
	lines->setColor_u8(colour(rgb));
	const auto& p = t.poses();
	for (size_t i = 1; i < p.size(); i++)
		lines->appendLine(p[i - 1].pose.x, p[i - 1].pose.y, p[i - 1].pose.z, p[i].pose.x, p[i].pose.y, p[i].pose.z);
	return lines;
}
}  // namespace

mrpt::opengl::COpenGLScene::Ptr buildScene3D(const ViewerModel& model, const TopViewOptions& o)
{
	auto scene = mrpt::opengl::COpenGLScene::Create();
	const auto& pos = model.positions3d();
	Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
	for (const auto& p : pos)
		if (p) lo = lo.cwiseMin(*p), hi = hi.cwiseMax(*p);
	if (lo.x() <= hi.x())
	{
		auto grid = mrpt::opengl::CGridPlaneXY::Create(float(lo.x() - 20), float(hi.x() + 20), float(lo.y() - 20),
													   float(hi.y() + 20), float(lo.z() - 2), 20.f);
		grid->setColor_u8(mrpt::img::TColor(200, 200, 200));
		grid->setName("ground");
		scene->insert(grid);
	}
	if (o.odometry) scene->insert(track(model.odometry(), kOdometry, "odometry"));
	if (o.optimised) scene->insert(track(model.optimised(), kOptimised, "optimised"));
	if (o.ground_truth) scene->insert(track(model.groundTruth(), kGroundTruth, "ground truth"));

	auto frames = mrpt::opengl::CPointCloudColoured::Create();
	frames->setName("frames");
	frames->setPointSize(5);
	const auto marks = model.marks(o.filter);
	for (size_t i = 0; i < pos.size(); i++)
	{
		if (!pos[i]) continue;
		const unsigned rgb = marks[i] == FrameMark::Accepted ? kRed : marks[i] == FrameMark::Rejected ? kGreen : kBlue;
		frames->push_back(float(pos[i]->x()), float(pos[i]->y()), float(pos[i]->z() + 0.5), float((rgb >> 16) & 0xff) / 255,
						  float((rgb >> 8) & 0xff) / 255, float(rgb & 0xff) / 255);
	}
	scene->insert(frames);

	auto loops = mrpt::opengl::CSetOfLines::Create();
	loops->setName("loops");
	loops->setColor_u8(colour(kRed));
	auto selected = mrpt::opengl::CSetOfLines::Create();
	selected->setName("selected loop");
	selected->setColor_u8(mrpt::img::TColor(0, 0, 0));
	selected->setLineWidth(4);
	const auto list = model.loops(o.filter);
	for (size_t k = 0; k < list.size(); k++)
	{
		const auto& q = pos[list[k]->query_frame];
		const auto& m = pos[list[k]->match_frame];
		if (!q || !m) continue;
		const bool is_selected = o.selected_loop && *o.selected_loop == k;
		if (!list[k]->accepted && !is_selected) continue;
		// Raised arcs would hide nothing here: the two ends are metres apart.
		(is_selected ? selected : loops)->appendLine(q->x(), q->y(), q->z() + 0.5, m->x(), m->y(), m->z() + 0.5);
	}
	scene->insert(loops);
	scene->insert(selected);
	return scene;
}

}  // namespace placerec
