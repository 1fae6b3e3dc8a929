/* Multi-sensor place recognition (placerec). */
// placerec-viewer: the window. Everything it draws comes from ViewerModel
// and LoopInspector (OpenCV pictures); this file turns them into bitmaps
// and mouse, keys, slider and menus into calls on them.
#include <placerec/app/CommandLine.h>
#include <placerec/io/InputError.h>

#include <mrpt/gui/CWxGLCanvasBase.h>
#include <wx/notebook.h>
#include <wx/slider.h>
#include <wx/wx.h>

#include <GL/gl.h>
#include <opencv2/imgproc.hpp>

#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <memory>

#include "LoopInspector.h"
#include "Scene3D.h"
#include "TrajectoryPlot.h"
#include "ViewerModel.h"

namespace placerec
{
namespace
{
const char* kUsage =
	"usage: placerec-viewer DIR [--rawlog DRIVE.rawlog] [--filter video|lidar|fused] [--loop K]\n"
	"                       [--frame F] [--view top|3d] [--screenshot FILE.png]\n"
	"Shows a placerec-detect output folder: the drive from above (frames blue, accepted\n"
	"loops red, loops rejected by verification green), and the evidence of the selected\n"
	"loop (both left images with the inlier matches, the clouds from above, the numbers).\n"
	"Mouse: wheel zooms, drag pans, click selects a loop. Keys: n / p next / previous\n"
	"loop, f fit, o / t / g toggle the odometry / optimised / ground-truth tracks.\n"
	"--loop K opens at the K-th loop of the filter, --frame F at a frame of the timeline;\n"
	"--view 3d opens the 3-D page (MRPT's OpenGL canvas: drag orbits, wheel zooms);\n"
	"--screenshot writes the two views\n"
	"as the window shows them and exits.\n";

wxBitmap toBitmap(const cv::Mat& bgr)
{
	cv::Mat rgb;
	cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
	wxImage image(rgb.cols, rgb.rows);
	std::copy(rgb.data, rgb.data + rgb.total() * 3, image.GetData());
	return wxBitmap(image);
}

struct Options
{
	std::string run_dir, rawlog, filter = "fused", screenshot;
	long loop = -1, frame = -1;
	std::string view = "top";
};

/** A panel that shows one picture, redrawn by its owner on resize. */
class PicturePanel : public wxPanel
{
   public:
	PicturePanel(wxWindow* parent, wxSize size) : wxPanel(parent, wxID_ANY, wxDefaultPosition, size)
	{
		SetBackgroundStyle(wxBG_STYLE_PAINT);
		Bind(wxEVT_PAINT, [this](wxPaintEvent&) {
			wxPaintDC dc(this);
			dc.SetBackground(*wxWHITE_BRUSH);
			dc.Clear();
			if (m_bitmap.IsOk()) dc.DrawBitmap(m_bitmap, 0, 0);
		});
	}
	void show(const cv::Mat& picture)
	{
		m_picture = picture.clone();
		m_bitmap = toBitmap(m_picture);
		Refresh();
	}
	const cv::Mat& picture() const { return m_picture; }

   private:
	cv::Mat m_picture;
	wxBitmap m_bitmap;
};

/** MRPT's OpenGL canvas, keeping the pixels of its last frame. */
class Canvas3D : public mrpt::gui::CWxGLCanvasBase
{
   public:
	using CWxGLCanvasBase::CWxGLCanvasBase;
	const cv::Mat& lastFrame() const { return m_last; }

   protected:
	void OnPostRender() override
	{
		GLint vp[4];
		glGetIntegerv(GL_VIEWPORT, vp);
		if (vp[2] <= 0 || vp[3] <= 0) return;
		cv::Mat rgb(vp[3], vp[2], CV_8UC3);
		glPixelStorei(GL_PACK_ALIGNMENT, 1);
		glReadPixels(vp[0], vp[1], vp[2], vp[3], GL_BGR, GL_UNSIGNED_BYTE, rgb.data);
		cv::flip(rgb, m_last, 0);  // OpenGL's rows run bottom up
	}

   private:
	cv::Mat m_last;
};

class ViewerFrame : public wxFrame
{
   public:
	ViewerFrame(ViewerModel model, const Options& o)
		: wxFrame(nullptr, wxID_ANY, "placerec-viewer: " + o.run_dir, wxDefaultPosition, wxSize(1500, 900)),
		  m_model(std::move(model))
	{
		m_draw.filter = o.filter;
		m_draw.ground_truth = !m_model.groundTruth().empty();
		m_draw.optimised = m_model.groundTruth().empty();
		auto* root = new wxBoxSizer(wxVERTICAL);
		auto* bar = new wxBoxSizer(wxHORIZONTAL);
		m_filter = new wxChoice(this, wxID_ANY);
		for (const auto& f : m_model.filters()) m_filter->Append(f);
		m_filter->SetStringSelection(o.filter);
		bar->Add(new wxStaticText(this, wxID_ANY, "loops of"), 0, wxALIGN_CENTER_VERTICAL | wxALL, 4);
		bar->Add(m_filter, 0, wxALL, 4);
		for (auto [label, flag] : {std::pair{"odometry", &m_draw.odometry}, std::pair{"optimised", &m_draw.optimised},
								   std::pair{"ground truth", &m_draw.ground_truth}})
		{
			auto* box = new wxCheckBox(this, wxID_ANY, label);
			box->SetValue(*flag);
			bool* target = flag;
			box->Bind(wxEVT_CHECKBOX, [this, target](wxCommandEvent& e) {
				*target = e.IsChecked();
				redrawTopView();
			});
			bar->Add(box, 0, wxALIGN_CENTER_VERTICAL | wxALL, 4);
		}
		m_status = new wxStaticText(this, wxID_ANY, "");
		bar->Add(m_status, 1, wxALIGN_CENTER_VERTICAL | wxALL, 4);
		root->Add(bar, 0, wxEXPAND);
		auto* views = new wxBoxSizer(wxHORIZONTAL);
		auto* pages = m_pages = new wxNotebook(this, wxID_ANY, wxDefaultPosition, wxSize(708, 740));
		m_top = new PicturePanel(pages, wxSize(700, 700));
		pages->AddPage(m_top, "from above");
		// MRPT's OpenGL canvas: drag orbits, right-drag or wheel zooms.
		m_canvas = new Canvas3D(pages, wxID_ANY, wxDefaultPosition, wxSize(700, 700));
		pages->AddPage(m_canvas, "3D");
		m_inspector = new PicturePanel(this, wxSize(780, 700));
		views->Add(pages, 0, wxALL, 2);
		views->Add(m_inspector, 0, wxALL, 2);
		root->Add(views, 1, wxEXPAND);
		m_timeline = new wxSlider(this, wxID_ANY, 0, 0, int(std::max<size_t>(1, m_model.frames()) - 1));
		root->Add(m_timeline, 0, wxEXPAND | wxALL, 4);
		SetSizer(root);
		auto* file = new wxMenu;
		file->Append(wxID_SAVE, "&Export view as PNG...\tCtrl-S");
		file->Append(wxID_EXIT, "&Quit\tCtrl-Q");
		auto* menus = new wxMenuBar;
		menus->Append(file, "&File");
		SetMenuBar(menus);

		m_view.width = 700;
		m_view.height = 700;
		m_view.fit(m_model.positions());
		m_canvas->setCameraPointing(float(m_view.centre.x()), float(m_view.centre.y()), 0.f);
		m_canvas->setZoomDistance(float(1.8 * m_view.width / m_view.pixels_per_m));
		m_canvas->setElevationDegrees(35.f);
		std::string note;
		for (const auto& p : m_model.problems()) note += (note.empty() ? "" : "; ") + p;
		m_status->SetLabel(note);

		m_filter->Bind(wxEVT_CHOICE, [this](wxCommandEvent&) {
			m_draw.filter = m_filter->GetStringSelection().ToStdString();
			select(std::nullopt);
		});
		m_timeline->Bind(wxEVT_SLIDER, [this](wxCommandEvent&) {
			m_draw.current_frame = size_t(m_timeline->GetValue());
			redrawTopView();
			showFrame(*m_draw.current_frame);
		});
		m_top->Bind(wxEVT_MOUSEWHEEL, [this](wxMouseEvent& e) {
			m_view.zoomAt({double(e.GetX()), double(e.GetY())}, e.GetWheelRotation() > 0 ? 1.25 : 0.8);
			redrawTopView();
		});
		m_top->Bind(wxEVT_LEFT_DOWN, [this](wxMouseEvent& e) {
			m_drag_from = e.GetPosition();
			m_dragged = false;
		});
		m_top->Bind(wxEVT_MOTION, [this](wxMouseEvent& e) {
			if (!e.Dragging() || !e.LeftIsDown()) return;
			const wxPoint d = e.GetPosition() - m_drag_from;
			m_drag_from = e.GetPosition();
			m_dragged = true;
			m_view.pan(d.x, d.y);
			redrawTopView();
		});
		m_top->Bind(wxEVT_LEFT_UP, [this](wxMouseEvent& e) {
			if (m_dragged) return;
			if (const auto k = loopNear(m_model, m_view, m_draw.filter, {double(e.GetX()), double(e.GetY())})) select(k);
		});
		Bind(wxEVT_CHAR_HOOK, [this](wxKeyEvent& e) {
			const int key = e.GetKeyCode();
			const size_t n = m_model.loops(m_draw.filter).size();
			if ((key == 'N' || key == WXK_RIGHT) && n)
				select(m_draw.selected_loop ? (*m_draw.selected_loop + 1) % n : 0);
			else if ((key == 'P' || key == WXK_LEFT) && n)
				select(m_draw.selected_loop ? (*m_draw.selected_loop + n - 1) % n : n - 1);
			else if (key == 'F')
				m_view.fit(m_model.positions()), redrawTopView();
			else if (key == 'O')
				m_draw.odometry = !m_draw.odometry, redrawTopView();
			else if (key == 'T')
				m_draw.optimised = !m_draw.optimised, redrawTopView();
			else if (key == 'G')
				m_draw.ground_truth = !m_draw.ground_truth, redrawTopView();
			else
				e.Skip();
		});
		Bind(wxEVT_MENU, [this](wxCommandEvent&) { exportPng(); }, wxID_SAVE);
		Bind(wxEVT_MENU, [this](wxCommandEvent&) { Close(); }, wxID_EXIT);

		if (o.view == "3d") m_pages->SetSelection(1);
		const size_t loops = m_model.loops(m_draw.filter).size();
		if (o.frame >= 0 && size_t(o.frame) < m_model.frames())
		{
			m_timeline->SetValue(int(o.frame));
			m_draw.current_frame = size_t(o.frame);
			showFrame(size_t(o.frame));
		}
		else if (o.loop >= 0 && size_t(o.loop) < loops)
			select(size_t(o.loop));
		else
		{
			if (o.loop >= 0)
				m_status->SetLabel(m_status->GetLabel() + (note.empty() ? "" : "; ") + "there is no loop " +
								   std::to_string(o.loop) + " (" + std::to_string(loops) + " loops)");
			select(std::nullopt);
		}
	}

	/** The two views side by side, as the window shows them (the 3-D page
	 * when it is the one showing). */
	cv::Mat screenshot() const
	{
		const bool three_d = m_pages->GetSelection() == 1 && !m_canvas->lastFrame().empty();
		const cv::Mat& a = three_d ? m_canvas->lastFrame() : m_top->picture();
		const cv::Mat& b = m_inspector->picture();
		cv::Mat out(std::max(a.rows, b.rows), a.cols + b.cols, CV_8UC3, cv::Scalar(255, 255, 255));
		a.copyTo(out(cv::Rect(0, 0, a.cols, a.rows)));
		b.copyTo(out(cv::Rect(a.cols, 0, b.cols, b.rows)));
		return out;
	}

   private:
	void redrawTopView()
	{
		cv::Mat picture;
		drawTopView(m_model, m_view, m_draw, picture);
		m_top->show(picture);
		m_canvas->setOpenGLSceneRef(buildScene3D(m_model, m_draw));
		m_canvas->Refresh(false);
	}

	void select(std::optional<size_t> loop)
	{
		m_draw.selected_loop = loop;
		redrawTopView();
		cv::Mat picture;
		if (loop)
		{
			const RunLoop& l = *m_model.loops(m_draw.filter).at(*loop);
			wxBusyCursor busy;
			const LoopEvidence e = gatherLoopEvidence(l, m_model.rawlog(), m_model.run().config);
			drawLoopInspector(e, 780, 700, picture);
			m_timeline->SetValue(int(l.query_frame));
		}
		else
			drawLoopInspector(LoopEvidence{}, 780, 700, picture);
		m_inspector->show(picture);
	}

	void showFrame(size_t frame)
	{
		// The timeline's frame: its loop of the filter if it has one, else
		// the frame's own image and scan.
		const auto loops = m_model.loops(m_draw.filter);
		for (size_t k = 0; k < loops.size(); k++)
			if (loops[k]->query_frame == frame) return select(k);
		m_draw.selected_loop.reset();
		redrawTopView();
		wxBusyCursor busy;
		cv::Mat picture;
		drawLoopInspector(gatherFrameEvidence(frame, m_model.rawlog(), m_model.run().config), 780, 700, picture);
		m_inspector->show(picture);
	}

	void exportPng()
	{
		wxFileDialog dialog(this, "Export view", "", "placerec-view.png", "PNG files (*.png)|*.png",
							wxFD_SAVE | wxFD_OVERWRITE_PROMPT);
		if (dialog.ShowModal() != wxID_OK) return;
		try
		{
			writePng(dialog.GetPath().ToStdString(), screenshot());
		}
		catch (const std::exception& e)
		{
			wxMessageBox(e.what(), "placerec-viewer", wxICON_ERROR);
		}
	}

	ViewerModel m_model;
	TopView m_view;
	TopViewOptions m_draw;
	wxChoice* m_filter;
	wxStaticText* m_status;
	PicturePanel *m_top, *m_inspector;
	Canvas3D* m_canvas;
	wxNotebook* m_pages;
	wxSlider* m_timeline;
	wxPoint m_drag_from;
	bool m_dragged = false;
};

Options g_options;
std::unique_ptr<ViewerModel> g_model;
int g_exit_code = 0;
}  // namespace

class ViewerApp : public wxApp
{
   public:
	bool OnInit() override
	{
		auto* frame = new ViewerFrame(std::move(*g_model), g_options);
		frame->Show();
		if (!g_options.screenshot.empty())
		{
			// After the window is up and drawn (the 3-D canvas paints on its
			// own schedule: give it a moment), write the views and leave.
			auto* timer = new wxTimer();
			timer->Bind(wxEVT_TIMER, [frame, timer](wxTimerEvent&) {
				timer->Stop();
				try
				{
					writePng(g_options.screenshot, frame->screenshot());
					std::cout << "placerec-viewer: wrote " << g_options.screenshot << "\n";
				}
				catch (const std::exception& e)
				{
					std::cerr << "placerec-viewer: error: " << e.what() << "\n";
					g_exit_code = 1;
				}
				frame->Close();
			});
			timer->StartOnce(g_options.view == "3d" ? 1500 : 200);
		}
		return true;
	}
	int OnExit() override { return g_exit_code; }
};

}  // namespace placerec

wxIMPLEMENT_APP_NO_MAIN(placerec::ViewerApp);

int main(int argc, char** argv)
{
	using namespace placerec;
	try
	{
		const CommandLine cl(std::vector<std::string>(argv + 1, argv + argc), {"rawlog", "filter", "loop", "frame", "view", "screenshot"},
							 {"help"});
		if (cl.has("help"))
		{
			std::cout << kUsage;
			return 0;
		}
		if (cl.positional().size() != 1) throw UsageError("give one placerec-detect output folder");
		g_options.run_dir = cl.positional()[0];
		g_options.rawlog = cl.get("rawlog");
		g_options.screenshot = cl.get("screenshot");
		g_options.loop = long(cl.getDouble("loop", -1));
		g_options.frame = long(cl.getDouble("frame", -1));
		g_options.view = cl.get("view", "top");
		if (g_options.view != "top" && g_options.view != "3d") throw UsageError("--view must be top or 3d");
		g_model = std::make_unique<ViewerModel>(ViewerModel::load(g_options.run_dir, g_options.rawlog));
		const auto& filters = g_model->filters();
		g_options.filter = cl.get("filter", "fused");
		if (std::find(filters.begin(), filters.end(), g_options.filter) == filters.end())
			throw UsageError("--filter: '" + g_options.filter + "' is not one of this run's (video, lidar, fused)");
		for (const auto& p : g_model->problems()) std::cerr << "placerec-viewer: " << p << "\n";
	}
	catch (const UsageError& e)
	{
		std::cerr << "placerec-viewer: " << e.what() << "\n(see placerec-viewer --help)\n";
		return 2;
	}
	catch (const std::exception& e)
	{
		std::cerr << "placerec-viewer: error: " << e.what() << "\n";
		return 1;
	}
	// GTK cannot start without a display, and wx then says only "Unable
	// to initialize GTK+"; say what to do instead.
	const char* x11 = std::getenv("DISPLAY");
	const char* wayland = std::getenv("WAYLAND_DISPLAY");
	if ((!x11 || !*x11) && (!wayland || !*wayland))
	{
		std::cerr << "placerec-viewer: error: no display to open the window on (DISPLAY is not set): run it on a "
					 "desktop, or under xvfb-run for --screenshot\n";
		return 1;
	}
	const int rc = wxEntry(argc, argv);
	return rc != 0 ? rc : g_exit_code;
}
