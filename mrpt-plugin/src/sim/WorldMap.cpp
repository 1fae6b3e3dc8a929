/* Multi-sensor place recognition (placerec). */
#include <placerec/io/AtomicFile.h>
#include <placerec/sim/Route.h>
#include <placerec/sim/World.h>
#include <placerec/sim/WorldMap.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <stdexcept>

namespace placerec::sim
{
void writeWorldMap(const std::string& png_path, const World& world, const Route& route)
{
	const double w_m = world.max_x - world.min_x, h_m = world.max_y - world.min_y;
	const double ppm = std::min(4.0, 1600 / std::max(w_m, h_m));
	const cv::Size size(int(std::ceil(w_m * ppm)), int(std::ceil(h_m * ppm)));
	// Image rows grow southwards: north is up.
	auto px = [&](double x, double y) { return cv::Point(int(std::lround((x - world.min_x) * ppm)), int(std::lround((world.max_y - y) * ppm))); };
	const bool urban = world.profile == Profile::Urban;
	cv::Mat img(size, CV_8UC3, urban ? cv::Scalar(205, 208, 210) : cv::Scalar(150, 190, 160));
	// Fields in the colour of their crop.
	for (const Field& f : world.fields)
	{
		static const cv::Scalar colours[] = {{150, 190, 160}, {140, 200, 175}, {120, 200, 225}, {95, 125, 150}, {110, 160, 120}};
		std::vector<cv::Point> outline;
		for (const Point2& p : f.outline) outline.push_back(px(p[0], p[1]));
		cv::fillPoly(img, std::vector<std::vector<cv::Point>>{outline}, colours[size_t(f.cover)], cv::LINE_AA);
	}

	for (const Street& s : world.network.streets)
	{
		std::vector<cv::Point> line;
		for (const Point2& p : s.points) line.push_back(px(p[0], p[1]));
		cv::polylines(img, line, false, s.gravel ? cv::Scalar(140, 170, 190) : cv::Scalar(90, 90, 90),
					  std::max(1, int(std::lround(s.width_m * ppm))), cv::LINE_AA);
	}
	auto fillBox = [&](const Box& b, const cv::Scalar& colour)
	{
		const double c = std::cos(b.yaw), s = std::sin(b.yaw);
		std::vector<cv::Point> corners;
		for (auto [u, v] : {std::pair{-1, -1}, {1, -1}, {1, 1}, {-1, 1}})
			corners.push_back(px(b.cx + c * u * b.half_x - s * v * b.half_y, b.cy + s * u * b.half_x + c * v * b.half_y));
		cv::fillConvexPoly(img, corners, colour, cv::LINE_AA);
	};
	for (const Box& b : world.boxes)
	{
		if (b.material == Material::Facade)
			fillBox(b, cv::Scalar(b.colour[2], b.colour[1], b.colour[0]));
	}
	// The cars parked when the day begins (others come and go).
	for (const ParkingSpace& p : world.parking)
		if (p.first)
		{
			std::vector<Box> car;
			appendCar(*p.first, p.cx, p.cy, 0, p.yaw, car);
			fillBox(car.front(), cv::Scalar(200, 120, 40));
		}
	for (const Cylinder& c : world.cylinders)
		if (c.material == Material::Facade || c.material == Material::Hay)
			cv::circle(img, px(c.cx, c.cy), std::max(1, int(c.radius * ppm)), cv::Scalar(c.colour[2], c.colour[1], c.colour[0]),
					   cv::FILLED, cv::LINE_AA);
	for (const Sphere& s : world.spheres)
		if (s.material == Material::Foliage)
			cv::circle(img, px(s.cx, s.cy), std::max(1, int(s.radius * ppm)), cv::Scalar(40, 110, 40), cv::FILLED, cv::LINE_AA);

	// The route, blue to red over time, drawn from samples every second.
	const double T = route.duration();
	cv::Point last = px(route.poseAt(0).x, route.poseAt(0).y);
	for (double t = 1; t <= T; t += 1)
	{
		const auto p = route.poseAt(t);
		const double f = t / T;
		const cv::Point q = px(p.x, p.y);
		cv::line(img, last, q, cv::Scalar(255 * (1 - f), 40, 255 * f), 2, cv::LINE_AA);
		last = q;
	}
	const auto start = route.poseAt(0);
	cv::circle(img, px(start.x, start.y), 7, cv::Scalar(255, 0, 0), 2, cv::LINE_AA);
	for (size_t i = 0; i < world.network.nodes.size(); i++)
		cv::putText(img, std::to_string(i), px(world.network.nodes[i][0], world.network.nodes[i][1]) + cv::Point(4, -4),
					cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);

	std::vector<uchar> png;
	cv::imencode(".png", img, png, {cv::IMWRITE_PNG_COMPRESSION, 6});
	AtomicOutputFile out(png_path);
	std::ofstream f(out.temporaryPath(), std::ios::binary);
	if (!f.write(reinterpret_cast<const char*>(png.data()), std::streamsize(png.size())) || !f.flush())
		throw std::runtime_error("cannot write the world map '" + png_path + "'");
	f.close();
	out.commit();
}

}  // namespace placerec::sim
