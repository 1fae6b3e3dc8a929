/* Multi-sensor place recognition (placerec). */
#pragma once
// What placerec-viewer shows, without wxWidgets: the run's frames, loops
// and trajectories, the top view's geometry and its picture. The window
// (ViewerApp.cpp) only displays these pictures and turns mouse and keys
// into calls here.

#include <placerec/core/Trajectory.h>
#include <placerec/eval/RunFolder.h>

#include <Eigen/Core>

#include <optional>
#include <string>
#include <vector>

namespace cv
{
class Mat;
}

namespace placerec
{
/** Colour of a frame's dot, as in the paper's figures 4 and 9. */
enum class FrameMark
{
	NoLoop,	 ///< blue
	Rejected,  ///< green: a tentative loop that verification rejected
	Accepted   ///< red
};

/** A run folder as the viewer needs it. */
class ViewerModel
{
   public:
	/** Reads the run (RunFolder: InputError for a folder that is not a
	 * run or a malformed loops.csv) and whatever trajectories it has;
	 * missing or unreadable trajectories and a missing rawlog are noted in
	 * problems(), not errors. `rawlog` overrides the report's. */
	static ViewerModel load(const std::string& run_dir, const std::string& rawlog = "");

	const RunFolder& run() const { return m_run; }
	size_t frames() const { return m_run.frames.size(); }
	/** The streams of the run's rows, then "fused". */
	const std::vector<std::string>& filters() const { return m_filters; }
	/** Each frame's position from above: ground truth where known, else the
	 * optimised trajectory, else odometry. */
	const std::vector<std::optional<Eigen::Vector2d>>& positions() const { return m_positions; }
	/** The same in 3-D (the 3-D view shows the terrain's relief). */
	const std::vector<std::optional<Eigen::Vector3d>>& positions3d() const { return m_positions3d; }
	/** Per frame, for one filter (a stream, or "fused": the loops handed to
	 * SLAM, with every stream's rejections). */
	std::vector<FrameMark> marks(const std::string& filter) const;
	/** The loops.csv rows of a filter, by query frame: a stream's tentative
	 * loops, or the fused loops. */
	std::vector<const RunLoop*> loops(const std::string& filter) const;

	const Trajectory& odometry() const { return m_odometry; }
	const Trajectory& optimised() const { return m_optimised; }
	const Trajectory& groundTruth() const { return m_ground_truth; }
	/** The rawlog the frames' images and scans come from, "" if missing. */
	const std::string& rawlog() const { return m_rawlog; }
	/** What could not be shown and why, one sentence each. */
	const std::vector<std::string>& problems() const { return m_problems; }

   private:
	RunFolder m_run;
	std::vector<std::string> m_filters;
	std::vector<std::optional<Eigen::Vector2d>> m_positions;
	std::vector<std::optional<Eigen::Vector3d>> m_positions3d;
	Trajectory m_odometry, m_optimised, m_ground_truth;
	std::string m_rawlog;
	std::vector<std::string> m_problems;
};

/** The top view's mapping from metres (x east, y north) to pixels. */
struct TopView
{
	int width = 800, height = 800;
	Eigen::Vector2d centre{0, 0};
	double pixels_per_m = 1;

	/** Centres and scales so that every position shows, with a margin. */
	void fit(const std::vector<std::optional<Eigen::Vector2d>>& positions);
	Eigen::Vector2d toScreen(const Eigen::Vector2d& world) const;
	Eigen::Vector2d toWorld(const Eigen::Vector2d& screen) const;
	/** Zooms by `factor` keeping the world point under `screen` in place. */
	void zoomAt(const Eigen::Vector2d& screen, double factor);
	void pan(double dx_px, double dy_px);
};

/** What the top view draws. */
struct TopViewOptions
{
	std::string filter = "fused";
	bool odometry = false, optimised = false, ground_truth = true;
	std::optional<size_t> current_frame;  ///< the timeline's frame, ringed
	std::optional<size_t> selected_loop;  ///< index into loops(filter), drawn thick
};

/** Draws the top view into `image` (8-bit BGR, view.width x view.height):
 * the chosen trajectories as lines, each frame a dot coloured by its mark,
 * loop edges between the two frames, a scale bar and a legend. */
void drawTopView(const ViewerModel& model, const TopView& view, const TopViewOptions& options, cv::Mat& image);

/** The loop nearest to a screen point (within `radius_px` of its query
 * frame's dot), as an index into loops(filter). */
std::optional<size_t> loopNear(
	const ViewerModel& model, const TopView& view, const std::string& filter, const Eigen::Vector2d& screen,
	double radius_px = 8);

}  // namespace placerec
