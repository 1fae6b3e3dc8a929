/* Multi-sensor place recognition (placerec). */
#include "Textures.h"

#include <placerec/core/SplitMix64.h>

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

namespace placerec::sim
{
namespace
{
/** A generator for one texture: the seed mixed (SplitMix64), so that
 * neighbouring seeds (consecutive pieces of ground) give unrelated
 * textures. Seeding cv::RNG with `seed | 1` gave seeds 2k and 2k + 1 the
 * same texture: pairs of identical road pieces 6 m apart. */
cv::RNG textureRng(uint64_t seed)
{
	SplitMix64 mix{seed};
	return cv::RNG(mix.next() | 1);
}

cv::Scalar bgr(const Rgb& c, double f = 1.0)
{
	return cv::Scalar(std::min(255.0, c[2] * f), std::min(255.0, c[1] * f), std::min(255.0, c[0] * f));
}

/** Adds smooth blotches (stains, weathering) and fine grain. */
void weather(cv::Mat& img, cv::RNG& rng, double blotch, double grain)
{
	cv::Mat low(std::max(2, img.rows / 24), std::max(2, img.cols / 24), CV_32F);
	rng.fill(low, cv::RNG::NORMAL, 0.0, blotch);
	cv::Mat up;
	cv::resize(low, up, img.size(), 0, 0, cv::INTER_CUBIC);
	cv::Mat fine(img.size(), CV_32F);
	rng.fill(fine, cv::RNG::NORMAL, 0.0, grain);
	cv::Mat delta = up + fine;
	cv::Mat f;
	img.convertTo(f, CV_32FC3);
	std::vector<cv::Mat> ch;
	cv::split(f, ch);
	for (auto& c : ch) c += delta;
	cv::merge(ch, f);
	f.convertTo(img, CV_8UC3);
}

/** Random marks standing for the letters of a sign. */
void lettering(cv::Mat& img, cv::Rect box, const cv::Scalar& ink, cv::RNG& rng)
{
	const int h = std::max(3, int(box.height * 0.6));
	int x = box.x + rng.uniform(2, std::max(3, box.width / 8));
	const int y = box.y + (box.height - h) / 2;
	while (x + h / 2 < box.x + box.width - 2)
	{
		const int w = std::max(2, int(h * rng.uniform(0.4, 0.8)));
		switch (rng.uniform(0, 4))
		{
			case 0: cv::rectangle(img, {x, y}, {x + w, y + h}, ink, std::max(1, h / 6)); break;
			case 1: cv::ellipse(img, {x + w / 2, y + h / 2}, {w / 2, h / 2}, 0, 0, 360, ink, std::max(1, h / 6)); break;
			case 2: cv::line(img, {x, y + h}, {x + w / 2, y}, ink, std::max(1, h / 6)); cv::line(img, {x + w / 2, y}, {x + w, y + h}, ink, std::max(1, h / 6)); break;
			default: cv::line(img, {x, y}, {x, y + h}, ink, std::max(1, h / 5)); cv::line(img, {x, y + h / 2}, {x + w, y + h / 2}, ink, std::max(1, h / 6)); break;
		}
		x += w + std::max(1, h / 4) + (rng.uniform(0, 6) == 0 ? h / 2 : 0);
	}
}

void window(cv::Mat& img, cv::Rect r, const FacadeStyle& style, cv::RNG& rng, double ppm)
{
	const cv::Scalar frame = rng.uniform(0, 3) == 0 ? cv::Scalar(40, 40, 40) : cv::Scalar(235, 235, 230);
	// Glass: dark, reflecting a bit of sky, some with curtains or blinds.
	const int sky = rng.uniform(0, 60);
	cv::rectangle(img, r, cv::Scalar(70 + sky, 55 + sky / 2, 40 + sky / 3), cv::FILLED);
	if (rng.uniform(0, 3) == 0)
	{
		const int drop = int(r.height * rng.uniform(0.2, 0.9));
		const cv::Scalar curtain(rng.uniform(120, 230), rng.uniform(120, 230), rng.uniform(120, 230));
		cv::rectangle(img, {r.x, r.y}, {r.x + r.width, r.y + drop}, curtain, cv::FILLED);
		for (int y = r.y + 2; y < r.y + drop; y += std::max(2, int(ppm * 0.12)))
			cv::line(img, {r.x, y}, {r.x + r.width, y}, curtain * 0.8, 1);
	}
	const int bar = std::max(1, int(ppm * 0.07));
	cv::rectangle(img, r, frame, bar);
	if (style.window_width_m > 1.1) cv::line(img, {r.x + r.width / 2, r.y}, {r.x + r.width / 2, r.y + r.height}, frame, bar);
	if (rng.uniform(0, 2) == 0) cv::line(img, {r.x, r.y + r.height / 3}, {r.x + r.width, r.y + r.height / 3}, frame, bar);
	// Sill.
	cv::rectangle(img, {r.x - bar * 2, r.y + r.height}, {r.x + r.width + bar * 2, r.y + r.height + bar * 2},
				  cv::Scalar(200, 200, 195), cv::FILLED);
}
/** A barn's long wall: a wide double door with its cross braces, a hay
 * loft hatch above it and a row of small windows. */
void barnDoors(cv::Mat& img, double x0, double len, double height_m, double ppm, cv::RNG& rng)
{
	const double door_w = std::min(len * 0.4, 5.0), door_h = 4.0;
	const double dx = x0 + (len - door_w) / 2 + rng.uniform(-1.0, 1.0);
	const cv::Scalar wood(rng.uniform(30, 80), rng.uniform(40, 90), rng.uniform(90, 160));
	const cv::Scalar trim(225, 228, 230);
	const int t = std::max(1, int(ppm * 0.12));
	for (int leaf = 0; leaf < 2; leaf++)
	{
		const cv::Rect r(int((dx + leaf * door_w / 2) * ppm), int((height_m - door_h) * ppm), int(door_w / 2 * ppm), int(door_h * ppm));
		cv::rectangle(img, r, wood, cv::FILLED);
		cv::rectangle(img, r, trim, t);
		cv::line(img, r.tl(), r.br(), trim, t);
		cv::line(img, {r.x + r.width, r.y}, {r.x, r.y + r.height}, trim, t);
	}
	const cv::Rect hatch(int((dx + door_w / 2 - 0.8) * ppm), int((height_m - door_h - 2.2) * ppm), int(1.6 * ppm), int(1.4 * ppm));
	cv::rectangle(img, hatch, wood * 0.8, cv::FILLED);
	cv::rectangle(img, hatch, trim, t);
	for (double x = 1.0; x < len - 1.0; x += rng.uniform(2.5, 3.5))
	{
		if (x + x0 > dx - 0.8 && x + x0 < dx + door_w + 0.3) continue;
		const cv::Rect w(int((x0 + x) * ppm), int((height_m - 2.6) * ppm), int(0.6 * ppm), int(0.6 * ppm));
		cv::rectangle(img, w, cv::Scalar(50, 45, 40), cv::FILLED);
		cv::rectangle(img, w, trim, std::max(1, t / 2));
	}
}
}  // namespace

cv::Mat facadeTexture(const FacadeStyle& style, const double walls[4], double height_m, double px_per_m)
{
	const double perimeter = walls[0] + walls[1] + walls[2] + walls[3];
	const int W = std::max(8, int(perimeter * px_per_m)), H = std::max(8, int(height_m * px_per_m));
	cv::Mat img(H, W, CV_8UC3, bgr(style.wall));
	cv::RNG rng(style.seed | 1);
	const double ppm = px_per_m;
	if (style.brick)
	{
		// Mortar courses every 0.3 m (several bricks: the texture's scale).
		for (double y = 0; y < height_m; y += 0.3)
			cv::line(img, {0, int(y * ppm)}, {W, int(y * ppm)}, bgr(style.wall, 0.8), 1);
	}
	if (style.planks)
	{
		// Weatherboards 0.15-0.2 m high, each a shade of its own, with a
		// shadow line under its lap and the odd knot or split.
		const double board = 0.15 + 0.05 * rng.uniform(0.0, 1.0);
		for (double y = 0; y < height_m; y += board)
		{
			const int y0 = int(y * ppm), y1 = int((y + board) * ppm);
			img.rowRange(std::min(H, y0), std::min(H, y1)) *= rng.uniform(0.88, 1.08);
			cv::line(img, {0, y1}, {W, y1}, bgr(style.wall, 0.55), 1);
			for (int k = 0; k < W / 40; k++)
			{
				const int x = rng.uniform(0, W);
				cv::line(img, {x, y0}, {x, y1}, bgr(style.wall, 0.7), 1);
			}
		}
	}
	weather(img, rng, style.brick ? 14.0 : style.planks ? 16.0 : 9.0, 6.0);

	double x0 = 0;
	const int floors = std::max(1, int(height_m / style.floor_height_m));
	for (int wall = 0; wall < 4; wall++)
	{
		const double len = walls[wall];
		const int slots = std::max(1, int((len - 1.0) / style.window_spacing_m));
		const double margin = (len - (slots - 1) * style.window_spacing_m) / 2;
		// Ground floor: a shop front with its sign, or a door among windows.
		const bool shop = style.shop_front && wall % 2 == 0;
		if (shop && style.planks)
			barnDoors(img, x0, len, height_m, ppm, rng);
		else if (shop)
		{
			const cv::Scalar sign_colour(rng.uniform(0, 255), rng.uniform(0, 255), rng.uniform(0, 255));
			const cv::Rect band(int((x0 + 0.5) * ppm), int((height_m - style.floor_height_m + 0.1) * ppm),
								int((len - 1.0) * ppm), int(0.7 * ppm));
			cv::rectangle(img, band, sign_colour, cv::FILLED);
			lettering(img, band, cv::mean(sign_colour)[0] > 128 ? cv::Scalar(20, 20, 20) : cv::Scalar(240, 240, 240), rng);
			for (double x = 0.8; x < len - 1.6; x += rng.uniform(2.0, 3.5))
			{
				const double w = std::min(len - 0.8 - x, rng.uniform(1.5, 3.0));
				window(img, cv::Rect(int((x0 + x) * ppm), int((height_m - 2.5) * ppm), int(w * ppm), int(1.9 * ppm)), style, rng, ppm);
			}
		}
		else
		{
			const int door = rng.uniform(0, slots);
			for (int s = 0; s < slots; s++)
			{
				const double cx = x0 + margin + s * style.window_spacing_m;
				if (s == door)
				{
					const cv::Rect d(int((cx - 0.5) * ppm), int((height_m - 2.2) * ppm), int(1.0 * ppm), int(2.2 * ppm));
					cv::rectangle(img, d, cv::Scalar(rng.uniform(20, 120), rng.uniform(20, 90), rng.uniform(20, 90)), cv::FILLED);
					cv::rectangle(img, d, cv::Scalar(30, 30, 30), std::max(1, int(ppm * 0.06)));
					cv::circle(img, {d.x + d.width * 4 / 5, d.y + d.height / 2}, std::max(1, int(ppm * 0.05)), cv::Scalar(40, 200, 220), cv::FILLED);
					continue;
				}
				window(img, cv::Rect(int((cx - style.window_width_m / 2) * ppm),
									 int((height_m - style.floor_height_m + 0.9) * ppm),
									 int(style.window_width_m * ppm), int(std::min(1.4, style.window_height_m) * ppm)), style, rng, ppm);
			}
		}
		// Upper floors; now and then a balcony, a blind or a missing window.
		for (int f = 1; f < floors; f++)
		{
			const double top = height_m - (f + 1) * style.floor_height_m;
			for (int s = 0; s < slots; s++)
			{
				if (rng.uniform(0, 14) == 0) continue;
				const double cx = x0 + margin + s * style.window_spacing_m;
				const cv::Rect r(int((cx - style.window_width_m / 2) * ppm),
								 int((top + (style.floor_height_m - style.window_height_m) / 2) * ppm),
								 int(style.window_width_m * ppm), int(style.window_height_m * ppm));
				window(img, r, style, rng, ppm);
				if (rng.uniform(0, 9) == 0)
					cv::rectangle(img, {r.x - int(0.3 * ppm), r.y + r.height}, {r.x + r.width + int(0.3 * ppm), r.y + r.height + int(0.25 * ppm)},
								  cv::Scalar(90, 90, 95), cv::FILLED);
			}
			// Floor band.
			if (!style.brick && rng.uniform(0, 2) == 0)
				cv::line(img, {int(x0 * ppm), int((top + style.floor_height_m) * ppm)}, {int((x0 + len) * ppm), int((top + style.floor_height_m) * ppm)},
						 bgr(style.wall, 0.75), std::max(1, int(ppm * 0.15)));
		}
		// Downpipes and corner edges.
		cv::line(img, {int((x0 + len - 0.2) * ppm), 0}, {int((x0 + len - 0.2) * ppm), H}, cv::Scalar(70, 70, 75), std::max(1, int(ppm * 0.1)));
		cv::line(img, {int(x0 * ppm), 0}, {int(x0 * ppm), H}, bgr(style.wall, 0.6), std::max(1, int(ppm * 0.1)));
		x0 += len;
	}
	return img;
}

namespace
{
/** Blades of grass: short strokes leaning every way, in tufts. */
void blades(cv::Mat& img, cv::RNG& rng, int count, const cv::Scalar& base, double length_px)
{
	for (int k = 0; k < count; k++)
	{
		const cv::Point c(rng.uniform(0, img.cols), rng.uniform(0, img.rows));
		const double shade = rng.uniform(0.6, 1.35);
		const int n = rng.uniform(3, 9);
		for (int b = 0; b < n; b++)
		{
			const cv::Point p = c + cv::Point(rng.uniform(-3, 4), rng.uniform(-3, 4));
			const double a = rng.uniform(-2.2, -0.9), len = length_px * rng.uniform(0.5, 1.3);
			cv::line(img, p, p + cv::Point(int(std::cos(a) * len), int(std::sin(a) * len)), base * (shade * rng.uniform(0.85, 1.15)), 1,
					 cv::LINE_AA);
		}
	}
}

/** Dots of one colour scattered in clusters: flowers, clods, stones. */
void speckles(cv::Mat& img, cv::RNG& rng, int clusters, int per_cluster, int spread, int r0, int r1,
			  const cv::Scalar& colour, double jitter)
{
	for (int k = 0; k < clusters; k++)
	{
		const cv::Point c(rng.uniform(0, img.cols), rng.uniform(0, img.rows));
		for (int d = 0; d < per_cluster; d++)
		{
			const cv::Point p = c + cv::Point(rng.uniform(-spread, spread + 1), rng.uniform(-spread, spread + 1));
			cv::circle(img, p, rng.uniform(r0, r1 + 1), colour * rng.uniform(1 - jitter, 1 + jitter), cv::FILLED, cv::LINE_AA);
		}
	}
}

/** Rows across the tile (along x), `period` pixels apart. */
void rows(cv::Mat& img, cv::RNG& rng, int period, const cv::Scalar& colour, int width, double wobble)
{
	for (int y = period / 2; y < img.rows; y += period)
	{
		const double phase = rng.uniform(0.0, 6.3);
		for (int x = 0; x < img.cols; x += 2)
		{
			const int yy = y + int(wobble * std::sin(phase + x * 0.05));
			cv::circle(img, {x, yy}, width, colour * rng.uniform(0.8, 1.2), cv::FILLED);
		}
	}
}
}  // namespace

cv::Mat roadTexture(bool gravel, double width_m, double length_m, uint64_t seed)
{
	const double ppm = gravel ? 24 : 16;
	const int W = int(length_m * ppm), H = int(width_m * ppm);
	cv::RNG rng = textureRng(seed);
	cv::Mat img(H, W, CV_8UC3, gravel ? cv::Scalar(120, 140, 150) : cv::Scalar(72, 72, 75));
	weather(img, rng, gravel ? 10.0 : 5.0, gravel ? 14.0 : 6.0);
	if (gravel)
	{
		// Two wheel tracks of packed gravel, loose stones of every size
		// between and beside them, a grass strip down the middle, grass
		// creeping in at the edges, potholes.
		for (double y : {0.3, 0.7})
			cv::line(img, {0, int(H * y)}, {W, int(H * y)}, cv::Scalar(105, 122, 132), int(0.5 * ppm));
		speckles(img, rng, W * H / 5000, 3, 20, 8, 20, cv::Scalar(100, 115, 125), 0.1);	// damp, darker patches
		speckles(img, rng, W * H / 300, 3, 4, 1, 2, cv::Scalar(150, 165, 175), 0.25);
		speckles(img, rng, W * H / 600, 2, 5, 1, 3, cv::Scalar(85, 100, 110), 0.25);
		speckles(img, rng, W * H / 4000, 2, 8, 2, 5, cv::Scalar(175, 180, 185), 0.2);
		for (int x = 0; x < W; x += 3)
			if (rng.uniform(0, 3) != 0)
				cv::line(img, {x, H / 2 + rng.uniform(-6, 7)}, {x + rng.uniform(-3, 4), H / 2 + rng.uniform(-10, 11)},
						 cv::Scalar(50, 120, 85) * rng.uniform(0.7, 1.3), 1, cv::LINE_AA);
		for (int k = 0; k < W / 3; k++)
		{
			const int x = rng.uniform(0, W), edge = rng.uniform(0, 2) ? rng.uniform(0, int(0.5 * ppm)) : H - rng.uniform(1, int(0.5 * ppm));
			cv::circle(img, {x, edge}, rng.uniform(1, 5), cv::Scalar(50, 110, 80) * rng.uniform(0.7, 1.3), cv::FILLED);
		}
		for (int k = 0; k < 2; k++)
		{
			if (rng.uniform(0, 2) == 0) continue;
			const cv::Point c(rng.uniform(0, W), rng.uniform(H / 5, H * 4 / 5));
			const cv::Size axes(rng.uniform(6, 16), rng.uniform(4, 10));
			cv::ellipse(img, c, axes, rng.uniform(0, 180), 0, 360, cv::Scalar(70, 85, 95), cv::FILLED, cv::LINE_AA);
			cv::ellipse(img, c, axes, 0, 0, 360, cv::Scalar(140, 155, 165), 1, cv::LINE_AA);
		}
		return img;
	}
	// Dashed centre line (3 m of 9), solid edge lines.
	for (double x = 0; x < length_m; x += 9)
		cv::rectangle(img, {int(x * ppm), H / 2 - 1}, {int((x + 3) * ppm), H / 2 + 2}, cv::Scalar(225, 225, 225), cv::FILLED);
	cv::line(img, {0, int(0.3 * ppm)}, {W, int(0.3 * ppm)}, cv::Scalar(215, 215, 215), 2);
	cv::line(img, {0, H - int(0.3 * ppm)}, {W, H - int(0.3 * ppm)}, cv::Scalar(215, 215, 215), 2);
	for (int k = 0; k < 3; k++)	 // patches and cracks
	{
		const cv::Point p(rng.uniform(0, W), rng.uniform(0, H));
		cv::line(img, p, p + cv::Point(rng.uniform(-40, 40), rng.uniform(-20, 20)), cv::Scalar(50, 50, 52), 1);
	}
	return img;
}

cv::Mat groundPatch(GroundCover cover, double width_m, double height_m, double px_per_m, uint64_t seed)
{
	// Painted at 64 px a metre, detail from single blades (2 cm) to
	// patches of a metre or more, then resampled to px_per_m. Counts are
	// per 8 m square.
	const int W = std::max(8, int(std::lround(width_m * 64))), H = std::max(8, int(std::lround(height_m * 64)));
	const double per = double(W) * H / (512.0 * 512.0);
	auto n = [per](int count) { return std::max(1, int(std::lround(count * per))); };
	const cv::Size N(W, H);
	cv::RNG rng = textureRng(seed * 31 + uint64_t(cover));
	cv::Mat img;
	switch (cover)
	{
		case GroundCover::Meadow:
			img = cv::Mat(N, CV_8UC3, cv::Scalar(55, 125, 100));
			weather(img, rng, 16.0, 10.0);
			speckles(img, rng, n(14), 4, 40, 14, 30, cv::Scalar(65, 140, 120), 0.15);  // lush patches
			speckles(img, rng, n(40), 12, 18, 4, 10, cv::Scalar(40, 95, 70), 0.15);	// dark clumps
			blades(img, rng, n(2500), cv::Scalar(60, 150, 125), 9);
			speckles(img, rng, n(25), 10, 14, 1, 2, cv::Scalar(60, 220, 240), 0.1);	 // buttercups
			speckles(img, rng, n(20), 8, 12, 1, 2, cv::Scalar(235, 235, 240), 0.05);  // daisies
			speckles(img, rng, n(8), 6, 10, 1, 2, cv::Scalar(170, 90, 160), 0.1);	// clover
			break;
		case GroundCover::Pasture:
			img = cv::Mat(N, CV_8UC3, cv::Scalar(70, 140, 120));
			weather(img, rng, 20.0, 8.0);
			speckles(img, rng, n(10), 4, 40, 14, 30, cv::Scalar(50, 115, 95), 0.15);  // rank grass
			speckles(img, rng, n(14), 5, 20, 6, 16, cv::Scalar(70, 110, 125), 0.15);  // bare, trodden earth
			blades(img, rng, n(1600), cv::Scalar(65, 155, 130), 6);
			speckles(img, rng, n(30), 3, 30, 5, 12, cv::Scalar(45, 100, 80), 0.2);  // tussocks
			break;
		case GroundCover::Wheat:
			img = cv::Mat(N, CV_8UC3, cv::Scalar(80, 170, 200));
			weather(img, rng, 14.0, 10.0);
			rows(img, rng, 12, cv::Scalar(60, 140, 175), 2, 1.5);
			blades(img, rng, n(3000), cv::Scalar(95, 190, 220), 7);
			speckles(img, rng, n(12), 6, 16, 2, 5, cv::Scalar(55, 115, 140), 0.2);  // lodged patches
			break;
		case GroundCover::Ploughed:
			img = cv::Mat(N, CV_8UC3, cv::Scalar(55, 80, 105));
			weather(img, rng, 14.0, 12.0);
			rows(img, rng, 26, cv::Scalar(35, 55, 75), 4, 3.0);  // furrows
			speckles(img, rng, n(400), 3, 6, 1, 4, cv::Scalar(80, 110, 135), 0.25);  // clods catching the light
			speckles(img, rng, n(200), 2, 5, 1, 3, cv::Scalar(30, 45, 60), 0.2);
			speckles(img, rng, n(40), 1, 0, 2, 4, cv::Scalar(170, 175, 180), 0.15);	// stones
			break;
		case GroundCover::CropRows:
			img = cv::Mat(N, CV_8UC3, cv::Scalar(60, 85, 110));
			weather(img, rng, 12.0, 10.0);
			for (int y = 24; y < H; y += 48)
				for (int x = rng.uniform(0, 10); x < W; x += rng.uniform(14, 24))
				{
					// A plant: a rosette of leaves on the row.
					const cv::Point c(x, y + rng.uniform(-3, 4));
					const cv::Scalar leaf = cv::Scalar(40, 140, 70) * rng.uniform(0.75, 1.25);
					for (int l = 0; l < 6; l++)
					{
						const double a = rng.uniform(0.0, 6.3);
						const int r = rng.uniform(5, 11);
						cv::ellipse(img, c + cv::Point(int(std::cos(a) * r), int(std::sin(a) * r)), {r, std::max(2, r / 3)},
									a * 180 / M_PI, 0, 360, leaf * rng.uniform(0.8, 1.2), cv::FILLED, cv::LINE_AA);
					}
				}
			speckles(img, rng, n(150), 2, 6, 1, 2, cv::Scalar(85, 115, 140), 0.2);
			break;
	}
	if (std::abs(px_per_m - 64) > 1e-9)
		cv::resize(img, img, cv::Size(std::max(2, int(std::lround(width_m * px_per_m))), std::max(2, int(std::lround(height_m * px_per_m)))),
				   0, 0, cv::INTER_AREA);
	return img;
}

cv::Mat leafTexture(int variant, uint64_t seed)
{
	// 512 px for 4 m of crown: leaves of 3-10 cm in clusters, lit and
	// shadowed, with dark holes into the crown between them.
	const int N = 512;
	cv::RNG rng = textureRng(seed * 131 + uint64_t(variant));
	static const cv::Scalar hues[] = {{30, 85, 45}, {35, 100, 60}, {25, 75, 55}, {40, 110, 80}};
	const cv::Scalar base = hues[variant % 4];
	cv::Mat img(N, N, CV_8UC3, base * 0.55);
	weather(img, rng, 18.0, 6.0);
	for (int k = 0; k < 5200; k++)
	{
		const cv::Point c(rng.uniform(0, N), rng.uniform(0, N));
		const int len = rng.uniform(4, 13);
		const double light = rng.uniform(0.5, 1.6);
		cv::ellipse(img, c, {len, std::max(2, len * 2 / 5)}, rng.uniform(0, 180), 0, 360, base * light, cv::FILLED, cv::LINE_AA);
	}
	speckles(img, rng, 120, 3, 10, 2, 6, base * 0.25, 0.2);	// gaps into the crown
	return img;
}

cv::Mat skyTexture(const Daylight& light, uint64_t seed)
{
	const int W = 2048, H = 512;
	cv::Mat img(H, W, CV_8UC3);
	for (int y = 0; y < H; y++)
	{
		// Row 0 is the top of the strip (zenith side).
		const double t = double(y) / (H - 1);
		const cv::Scalar c(255 * (light.sky_zenith[2] + (light.sky_horizon[2] - light.sky_zenith[2]) * t),
						   255 * (light.sky_zenith[1] + (light.sky_horizon[1] - light.sky_zenith[1]) * t),
						   255 * (light.sky_zenith[0] + (light.sky_horizon[0] - light.sky_zenith[0]) * t));
		img.row(y).setTo(c);
	}
	// Clouds: clusters of soft ellipses, lit like the sky around them.
	cv::RNG rng(seed | 1);
	cv::Mat clouds(H, W, CV_8UC1, cv::Scalar(0));
	for (int k = 0; k < 70; k++)
	{
		const cv::Point c(rng.uniform(60, W - 60), rng.uniform(20, H * 3 / 4));
		for (int b = 0; b < 8; b++)
			cv::ellipse(clouds, c + cv::Point(rng.uniform(-50, 50), rng.uniform(-10, 10)),
						{rng.uniform(8, 40), rng.uniform(4, 14)}, 0, 0, 360, cv::Scalar(rng.uniform(120, 255)), cv::FILLED);
	}
	cv::GaussianBlur(clouds, clouds, {0, 0}, 2.0);
	// Clouds reflect the sun and the sky: white at noon, the colour of the
	// dusk sky after sunset.
	double cloud[3];
	for (int ch = 0; ch < 3; ch++)
		cloud[ch] = 255 * std::min(1.0, 1.7 * light.ambient[2 - ch] + 0.9 * light.sun[2 - ch] + 0.6 * light.sky_horizon[2 - ch]);
	for (int y = 0; y < H; y++)
		for (int x = 0; x < W; x++)
		{
			const double a = clouds.at<uint8_t>(y, x) / 255.0;
			auto& p = img.at<cv::Vec3b>(y, x);
			for (int ch = 0; ch < 3; ch++) p[ch] = cv::saturate_cast<uint8_t>(p[ch] * (1 - a) + cloud[ch] * a);
		}
	return img;
}

}  // namespace placerec::sim
