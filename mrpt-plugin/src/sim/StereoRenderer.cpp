/* Multi-sensor place recognition (placerec). */
#include <mrpt/img/CImage.h>
#include <mrpt/opengl/CFBORender.h>
#include <mrpt/opengl/COpenGLScene.h>
#include <mrpt/opengl/CSetOfObjects.h>
#include <mrpt/opengl/CSetOfTexturedTriangles.h>
#include <mrpt/opengl/CSetOfTriangles.h>
#include <mrpt/poses/CPose3D.h>
#include <placerec/sim/SimRandom.h>
#include <placerec/sim/StereoRenderer.h>

#include <opencv2/core.hpp>

#include <array>
#include <cmath>

#include "Textures.h"

namespace placerec::sim
{
using mrpt::math::TPoint3Df;
using mrpt::opengl::TTriangle;

namespace
{
mrpt::img::TColor colourOf(const Rgb& c, double f = 1.0)
{
	auto ch = [f](uint8_t v) { return uint8_t(std::clamp(v * f, 0.0, 255.0)); };
	return {ch(c[0]), ch(c[1]), ch(c[2])};
}

/** The 80 faces of an icosahedron subdivided once, fitted to the sphere,
 * anticlockwise seen from outside. */
template <typename Face>
void sphereFaces(const Sphere& s, Face&& face_out)
{
	const double t = (1 + std::sqrt(5.0)) / 2;
	std::vector<std::array<double, 3>> v = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
											{0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
	const int f[20][3] = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
						  {11, 10, 2}, {10, 7, 6}, {7, 1, 8},	{3, 9, 4},	{3, 4, 2},	 {3, 2, 6}, {3, 6, 8},
						  {3, 8, 9},  {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},	 {9, 8, 1}};
	auto unit = [](std::array<double, 3> p)
	{
		const double n = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
		return std::array<double, 3>{p[0] / n, p[1] / n, p[2] / n};
	};
	auto mid = [&](const std::array<double, 3>& a, const std::array<double, 3>& b)
	{ return unit({a[0] + b[0], a[1] + b[1], a[2] + b[2]}); };
	auto P = [&](const std::array<double, 3>& u)
	{ return TPoint3Df(float(s.cx + s.radius * u[0]), float(s.cy + s.radius * u[1]), float(s.cz + s.radius * u[2])); };
	for (const auto& face : f)
	{
		const auto a = unit(v[face[0]]), b = unit(v[face[1]]), c = unit(v[face[2]]);
		const auto ab = mid(a, b), bc = mid(b, c), ca = mid(c, a);
		for (const auto& tri : {std::array{a, ab, ca}, std::array{ab, b, bc}, std::array{ca, bc, c}, std::array{ab, bc, ca}})
			face_out(P(tri[0]), P(tri[1]), P(tri[2]));
	}
}

/** Triangles of one colour; quads are given anticlockwise seen from the
 * side they face. */
struct SolidMesh
{
	mrpt::opengl::CSetOfTriangles::Ptr mesh = mrpt::opengl::CSetOfTriangles::Create();

	void triangle(const TPoint3Df& a, const TPoint3Df& b, const TPoint3Df& c, const mrpt::img::TColor& col)
	{
		TTriangle t(a, b, c);
		for (auto& v : t.vertices) v.setColor(col);
		mesh->insertTriangle(t);
	}
	void quad(const TPoint3Df& a, const TPoint3Df& b, const TPoint3Df& c, const TPoint3Df& d,
			  const mrpt::img::TColor& col)
	{
		triangle(a, b, c, col);
		triangle(a, c, d, col);
	}
	/** A yawed box: four sides and the top (the bottom is never seen). */
	void box(double cx, double cy, double z0, double hx, double hy, double h, double yaw,
			 const mrpt::img::TColor& side, const mrpt::img::TColor& top)
	{
		const double c = std::cos(yaw), s = std::sin(yaw);
		auto P = [&](double lx, double ly, double z)
		{ return TPoint3Df(float(cx + c * lx - s * ly), float(cy + s * lx + c * ly), float(z)); };
		const double xs[4] = {-hx, hx, hx, -hx}, ys[4] = {-hy, -hy, hy, hy};
		for (int k = 0; k < 4; k++)
		{
			const int n = (k + 1) % 4;
			quad(P(xs[k], ys[k], z0), P(xs[n], ys[n], z0), P(xs[n], ys[n], z0 + h), P(xs[k], ys[k], z0 + h), side);
		}
		quad(P(-hx, -hy, z0 + h), P(hx, -hy, z0 + h), P(hx, hy, z0 + h), P(-hx, hy, z0 + h), top);
	}
	void prism(const Cylinder& cy, const mrpt::img::TColor& col)
	{
		const int n = 8;
		for (int k = 0; k < n; k++)
		{
			const double a0 = 2 * M_PI * k / n, a1 = 2 * M_PI * (k + 1) / n;
			const TPoint3Df p0(float(cy.cx + cy.radius * std::cos(a0)), float(cy.cy + cy.radius * std::sin(a0)), float(cy.z0));
			const TPoint3Df p1(float(cy.cx + cy.radius * std::cos(a1)), float(cy.cy + cy.radius * std::sin(a1)), float(cy.z0));
			const TPoint3Df q0(p0.x, p0.y, float(cy.z1)), q1(p1.x, p1.y, float(cy.z1));
			quad(p0, p1, q1, q0, col);
			triangle(TPoint3Df(float(cy.cx), float(cy.cy), float(cy.z1)), q0, q1, col);
		}
	}
	/** An icosahedron subdivided once (80 faces) in one shade. */
	void sphere(const Sphere& s, const mrpt::img::TColor& col)
	{
		sphereFaces(s, [&](const TPoint3Df& a, const TPoint3Df& b, const TPoint3Df& c) { triangle(a, b, c, col); });
	}
	/** An icosahedron subdivided once (80 faces), each face's shade
	 * jittered (lamp heads, domes). */
	void sphere(const Sphere& s, SimRandom& rng)
	{
		sphereFaces(s, [&](const TPoint3Df& a, const TPoint3Df& b, const TPoint3Df& c)
					{ triangle(a, b, c, colourOf(s.colour, rng.uniform(0.7, 1.3))); });
	}
};

/** A textured quad with each corner's texture coordinates (u, v). */
void texturedQuadUV(mrpt::opengl::CSetOfTexturedTriangles& set, const TPoint3Df& a, const TPoint3Df& b,
					const TPoint3Df& c, const TPoint3Df& d, const std::array<std::array<float, 2>, 4>& uv)
{
	const TPoint3Df* p[4] = {&a, &b, &c, &d};
	for (const auto& tri : {std::array{0, 1, 2}, std::array{0, 2, 3}})
	{
		TTriangle t(*p[tri[0]], *p[tri[1]], *p[tri[2]]);
		for (int k = 0; k < 3; k++)
		{
			t.vertices[size_t(k)].uv = {uv[size_t(tri[size_t(k)])][0], uv[size_t(tri[size_t(k)])][1]};
			t.vertices[size_t(k)].setColor({255, 255, 255});
		}
		set.insertTriangle(t);
	}
}

/** A textured quad; (u0, v0) at a, anticlockwise a-b-c-d, v grows down the
 * texture image: a=(u0,v1) bottom-left, b=(u1,v1), c=(u1,v0), d=(u0,v0)
 * (walls are given bottom edge first). */
void texturedQuad(mrpt::opengl::CSetOfTexturedTriangles& set, const TPoint3Df& a, const TPoint3Df& b,
				  const TPoint3Df& c, const TPoint3Df& d, float u0, float u1, float v0, float v1)
{
	texturedQuadUV(set, a, b, c, d, {{{u0, v1}, {u1, v1}, {u1, v0}, {u0, v0}}});
}

/** Packs many textures into a few large atlas images, shelf by shelf:
 * MRPT keeps at most 192 textures alive per process, fewer than a world has
 * facades or pieces of ground. Add every texture first, then finish(), then
 * ask for texture coordinates. */
class TextureAtlases
{
   public:
	struct Place
	{
		size_t atlas = 0;
		cv::Rect rect;
	};

	Place add(const cv::Mat& tex)
	{
		if (m_x + tex.cols > kSize)
		{
			m_x = 0;
			m_y += m_shelf + kGap;
			m_shelf = 0;
		}
		if (m_images.empty() || m_y + tex.rows > kSize)
		{
			m_images.emplace_back(kSize, kSize, CV_8UC3, cv::Scalar(128, 128, 128));
			m_x = m_y = m_shelf = 0;
		}
		const Place p{m_images.size() - 1, cv::Rect(m_x, m_y, tex.cols, tex.rows)};
		tex.copyTo(m_images.back()(p.rect));
		m_x += tex.cols + kGap;
		m_shelf = std::max(m_shelf, tex.rows);
		return p;
	}

	/** The atlases as textured-triangle sets (the last one cut to the rows
	 * used), in the order of Place::atlas. */
	const std::vector<mrpt::opengl::CSetOfTexturedTriangles::Ptr>& finish()
	{
		if (!m_images.empty()) m_images.back() = m_images.back().rowRange(0, std::max(1, m_y + m_shelf)).clone();
		for (const cv::Mat& a : m_images)
		{
			m_sets.push_back(mrpt::opengl::CSetOfTexturedTriangles::Create());
			m_sets.back()->assignImage(mrpt::img::CImage(a, mrpt::img::DEEP_COPY));
		}
		return m_sets;
	}

	/** Texture coordinate of the fraction (fx, fy) across a placed texture. */
	std::array<float, 2> uv(const Place& p, double fx, double fy) const
	{
		const cv::Mat& a = m_images[p.atlas];
		return {float((p.rect.x + fx * p.rect.width) / a.cols), float((p.rect.y + fy * p.rect.height) / a.rows)};
	}
	mrpt::opengl::CSetOfTexturedTriangles& set(const Place& p) { return *m_sets[p.atlas]; }
	const std::vector<mrpt::opengl::CSetOfTexturedTriangles::Ptr>& finishedSets() const { return m_sets; }

   private:
	static constexpr int kSize = 4096, kGap = 2;
	std::vector<cv::Mat> m_images;
	std::vector<mrpt::opengl::CSetOfTexturedTriangles::Ptr> m_sets;
	int m_x = 0, m_y = 0, m_shelf = 0;
};

mrpt::img::CImage toImage(const cv::Mat& bgr)
{
	return mrpt::img::CImage(bgr, mrpt::img::DEEP_COPY);
}
}  // namespace

struct StereoRenderer::Impl
{
	const World& world;
	Daylight light;
	StereoRigOptions rig;
	mrpt::opengl::COpenGLScene scene;
	/** Everything drawn, moved each frame so that the camera is within a
	 * metre of the origin (renderAt). */
	mrpt::opengl::CSetOfObjects::Ptr world_root = mrpt::opengl::CSetOfObjects::Create();
	/** What is there only at the frame's time (parked and passing cars,
	 * pedestrians): drawn again for every frame. */
	mrpt::opengl::CSetOfObjects::Ptr transient_root = mrpt::opengl::CSetOfObjects::Create();
	std::unique_ptr<mrpt::opengl::CFBORender> fbo;
	mrpt::img::TCamera camera;
	/** The camera as the frame buffer renders it: wider, when the width is not a multiple of 4. */
	mrpt::img::TCamera render_camera;
	SolidMesh solids, unlit;

	/** The renderer is given the light times its render_scale. */
	Impl(const World& w, const Daylight& l, const StereoRigOptions& r)
		: world(w), light(l.scaledForRendering()), rig(r), render_scale(l.render_scale)
	{
	}
	double render_scale;

	void build()
	{
		auto vp = scene.getViewport();
		vp->setCustomBackgroundColor({light.sky_horizon[0], light.sky_horizon[1], light.sky_horizon[2]});
		vp->setViewportClipDistances(0.3f, 4000.0f);
		auto& lp = vp->lightParameters();
		lp.diffuse = {light.sun[0], light.sun[1], light.sun[2], 1.0f};
		lp.ambient = {light.ambient[0], light.ambient[1], light.ambient[2], 1.0f};
		lp.specular = {0, 0, 0, 1};
		if (light.to_sun[2] > 0)
			lp.direction = {float(-light.to_sun[0]), float(-light.to_sun[1]), float(-light.to_sun[2])};
		else
			lp.direction = {0, 0, -1};

		ground();
		roads();
		buildings();
		props();
		sky();
		world_root->insert(solids.mesh);
		unlit.mesh->enableLight(false);
		world_root->insert(unlit.mesh);
		world_root->insert(transient_root);
		scene.insert(world_root);
	}

	void showTransients(const Primitives* transients)
	{
		transient_root->clear();
		if (!transients || transients->empty()) return;
		SolidMesh mesh;
		for (const Box& b : transients->boxes)
			mesh.box(b.cx, b.cy, b.z0, b.half_x, b.half_y, b.height, b.yaw, colourOf(b.colour), colourOf(b.colour));
		for (const Cylinder& c : transients->cylinders) mesh.prism(c, colourOf(c.colour));
		for (const Sphere& s : transients->spheres) mesh.sphere(s, colourOf(s.colour));
		transient_root->insert(mesh.mesh);
	}

	void ground()
	{
		const double m = 500;
		const double x0 = world.min_x - m, x1 = world.max_x + m, y0 = world.min_y - m, y1 = world.max_y + m;
		if (world.terrain.waves.empty())
		{
			solids.quad({float(x0), float(y0), 0}, {float(x1), float(y0), 0}, {float(x1), float(y1), 0},
						{float(x0), float(y1), 0}, {75, 75, 78});
			return;
		}
		// Sixteen tiles of each ground cover; each 8 m cell shows one of its
		// field's, mirrored and (without rows) turned at random, so that
		// the tiles do not repeat visibly. Near the roads the verges are
		// unique (roads()).
		constexpr int covers = 5, tiles = 16;
		std::vector<TextureAtlases> atlas(covers);
		std::vector<std::vector<TextureAtlases::Place>> placed(covers);
		for (int k = 0; k < covers; k++)
			for (int t = 0; t < tiles; t++)
				placed[size_t(k)].push_back(atlas[size_t(k)].add(groundPatch(GroundCover(k), 8, 8, 64, world.seed * 131 + uint64_t(t))));
		for (auto& a : atlas) a.finish();
		SimRandom rng = SimRandom::stream(world.seed, "render-ground");
		const double cell = 8;
		for (double x = x0; x < x1; x += cell)
			for (double y = y0; y < y1; y += cell)
			{
				auto P = [&](double px, double py) { return TPoint3Df(float(px), float(py), float(world.terrain.height(px, py))); };
				const int f = fieldAt(world.fields, x + cell / 2, y + cell / 2);
				const Field* field = f >= 0 ? &world.fields[size_t(f)] : nullptr;
				const GroundCover cover = field ? field->cover : GroundCover::Meadow;
				const bool has_rows = cover == GroundCover::Wheat || cover == GroundCover::Ploughed || cover == GroundCover::CropRows;
				// Rows run along the tile's u axis: along x, or along y for a
				// field whose rows run closer to north-south.
				const bool transpose = has_rows ? std::abs(std::sin(field->row_direction)) > std::abs(std::cos(field->row_direction))
												: rng.chance(0.5);
				const bool flip_u = rng.chance(0.5), flip_v = rng.chance(0.5);
				const auto& place = placed[size_t(cover)][size_t(rng.integer(0, tiles - 1))];
				// Texture coordinates of the cell's corners (x, y), (x+1, y),
				// (x+1, y+1), (x, y+1).
				std::array<std::array<float, 2>, 4> uv{{{0, 1}, {1, 1}, {1, 0}, {0, 0}}};
				for (auto& t : uv)
				{
					if (transpose) t = {1 - t[1], 1 - t[0]};
					if (flip_u) t[0] = 1 - t[0];
					if (flip_v) t[1] = 1 - t[1];
					t = atlas[size_t(cover)].uv(place, t[0], t[1]);
				}
				texturedQuadUV(atlas[size_t(cover)].set(place), P(x, y), P(x + cell, y), P(x + cell, y + cell), P(x, y + cell), uv);
			}
		for (auto& a : atlas)
			for (auto& set : a.finishedSets()) world_root->insert(set);
	}

	/** A street's centre line cut into pieces of at most `piece` metres,
	 * and the mitred normal (to the left) at each cut, so that strips
	 * along it leave no gaps on curves. */
	static void cutStreet(const Street& r, double piece, std::vector<std::array<double, 2>>& line,
						  std::vector<std::array<double, 2>>& normal)
	{
		line = {r.points.front()};
		for (size_t k = 1; k < r.points.size(); k++)
		{
			const auto& a = r.points[k - 1];
			const auto& b = r.points[k];
			const int n = std::max(1, int(std::ceil(std::hypot(b[0] - a[0], b[1] - a[1]) / piece)));
			for (int i = 1; i <= n; i++) line.push_back({a[0] + (b[0] - a[0]) * i / n, a[1] + (b[1] - a[1]) * i / n});
		}
		normal.assign(line.size(), {0, 0});
		for (size_t k = 0; k < line.size(); k++)
		{
			const auto& p0 = line[k > 0 ? k - 1 : k];
			const auto& p1 = line[k + 1 < line.size() ? k + 1 : k];
			const double dx = p1[0] - p0[0], dy = p1[1] - p0[1], n = std::hypot(dx, dy);
			normal[k] = {-dy / n, dx / n};
		}
	}

	/** Every piece of road (6 m of gravel, 18 m of asphalt) and of the
	 * rural 5 m verges beside it (its field's cover) is a texture of its
	 * own. Tiled ground repeats exactly, and a camera that sees the same
	 * stones or the same asphalt at two places sees a consistent pose
	 * between them: a false loop no real road offers. The verges lie below
	 * the road, so a junction's road covers its neighbours' verges. */
	void roads()
	{
		const bool rural = world.profile != Profile::Urban;
		const double piece = rural ? 6.0 : 18.0, verge = 5.0, road_lift = rural ? 0.05 : 0.02, verge_lift = 0.03,
					 ppm = 24;
		struct Piece
		{
			TextureAtlases::Place place;
			std::array<TPoint3Df, 4> corners;  // anticlockwise from (start, right)
			float along;					   // share of the texture's length used
		};
		TextureAtlases atlas;
		std::vector<Piece> pieces;
		uint64_t n = 0;
		std::vector<std::array<double, 2>> line, normal;
		for (const Street& r : world.network.streets)
		{
			cutStreet(r, piece, line, normal);
			const double hw = r.width_m / 2;
			auto P = [&](size_t k, double side, double lift)
			{
				const double x = line[k][0] + normal[k][0] * side, y = line[k][1] + normal[k][1] * side;
				return TPoint3Df(float(x), float(y), float(world.terrain.height(x, y) + lift));
			};
			for (size_t k = 1; k < line.size(); k++)
			{
				const float along = float(std::hypot(line[k][0] - line[k - 1][0], line[k][1] - line[k - 1][1]) / piece);
				const uint64_t seed = world.seed * 1000003 + n++;
				pieces.push_back({atlas.add(roadTexture(rural, r.width_m, piece, seed)),
								  {P(k - 1, -hw, road_lift), P(k, -hw, road_lift), P(k, hw, road_lift), P(k - 1, hw, road_lift)},
								  along});
				if (!rural) continue;
				for (int side : {-1, 1})
				{
					const double mx = (line[k - 1][0] + line[k][0]) / 2 + (normal[k - 1][0] + normal[k][0]) / 2 * side * (hw + verge / 2);
					const double my = (line[k - 1][1] + line[k][1]) / 2 + (normal[k - 1][1] + normal[k][1]) / 2 * side * (hw + verge / 2);
					const int f = fieldAt(world.fields, mx, my);
					const GroundCover cover = f >= 0 ? world.fields[size_t(f)].cover : GroundCover::Meadow;
					const double inner = side * hw, outer = side * (hw + verge);
					const double lo = std::min(inner, outer), hi = std::max(inner, outer);
					pieces.push_back({atlas.add(groundPatch(cover, piece, verge, ppm, seed * 2 + uint64_t(side > 0))),
									  {P(k - 1, lo, verge_lift), P(k, lo, verge_lift), P(k, hi, verge_lift), P(k - 1, hi, verge_lift)},
									  along});
				}
			}
		}
		atlas.finish();
		for (const Piece& p : pieces)
		{
			// texturedQuad's corners: a (u0, v1), b (u1, v1), c (u1, v0), d (u0, v0).
			const auto a = atlas.uv(p.place, 0, 1), b = atlas.uv(p.place, p.along, 1), c = atlas.uv(p.place, p.along, 0),
					   d = atlas.uv(p.place, 0, 0);
			texturedQuadUV(atlas.set(p.place), p.corners[0], p.corners[1], p.corners[2], p.corners[3],
						   {{{a[0], a[1]}, {b[0], b[1]}, {c[0], c[1]}, {d[0], d[1]}}});
		}
		for (auto& set : atlas.finishedSets()) world_root->insert(set);
	}

	/** Facades go into atlas textures, each building's four walls side by
	 * side at up to 10 px a metre. */
	void buildings()
	{
		struct Placed
		{
			size_t building;
			TextureAtlases::Place place;
			std::array<double, 4> walls;  // lengths, metres, in texture order
		};
		TextureAtlases atlas;
		std::vector<Placed> placed;
		for (size_t i = 0; i < world.buildings.size(); i++)
		{
			const Building& b = world.buildings[i];
			const Box& box = world.boxes[b.box];
			const std::array<double, 4> walls{2 * box.half_x, 2 * box.half_y, 2 * box.half_x, 2 * box.half_y};
			const double perimeter = walls[0] + walls[1] + walls[2] + walls[3];
			const double ppm = std::min(10.0, (4096 - 4) / perimeter);
			placed.push_back({i, atlas.add(facadeTexture(b.style, walls.data(), box.height, ppm)), walls});
		}
		atlas.finish();
		for (const Placed& p : placed)
		{
			const Box& box = world.boxes[world.buildings[p.building].box];
			const auto& walls = p.walls;
			const double perimeter = walls[0] + walls[1] + walls[2] + walls[3];
			const double c = std::cos(box.yaw), s = std::sin(box.yaw);
			auto P = [&](double lx, double ly, double z)
			{ return TPoint3Df(float(box.cx + c * lx - s * ly), float(box.cy + s * lx + c * ly), float(z)); };
			const double xs[4] = {-box.half_x, box.half_x, box.half_x, -box.half_x};
			const double ys[4] = {-box.half_y, -box.half_y, box.half_y, box.half_y};
			double u = 0;
			const double top = box.z0 + box.height;
			for (int k = 0; k < 4; k++)
			{
				const int n = (k + 1) % 4;
				const auto bl = atlas.uv(p.place, u / perimeter, 1), br = atlas.uv(p.place, (u + walls[k]) / perimeter, 1);
				const auto tr = atlas.uv(p.place, (u + walls[k]) / perimeter, 0), tl = atlas.uv(p.place, u / perimeter, 0);
				texturedQuadUV(atlas.set(p.place), P(xs[k], ys[k], box.z0), P(xs[n], ys[n], box.z0), P(xs[n], ys[n], top),
							   P(xs[k], ys[k], top), {{{bl[0], bl[1]}, {br[0], br[1]}, {tr[0], tr[1]}, {tl[0], tl[1]}}});
				u += walls[k];
			}
			solids.quad(P(-box.half_x, -box.half_y, top), P(box.half_x, -box.half_y, top),
						P(box.half_x, box.half_y, top), P(-box.half_x, box.half_y, top), colourOf(box.colour, 0.45));
		}
		for (auto& set : atlas.finishedSets()) world_root->insert(set);
	}

	void props()
	{
		SimRandom rng = SimRandom::stream(world.seed, "render-props");
		for (const Box& b : world.boxes)
		{
			if (b.building >= 0) continue;
			const auto col = colourOf(b.colour);
			solids.box(b.cx, b.cy, b.z0, b.half_x, b.half_y, b.height, b.yaw, col,
					   b.material == Material::Kerb ? colourOf(b.colour, 0.92) : col);
		}
		for (const Cylinder& c : world.cylinders) solids.prism(c, colourOf(c.colour));
		// Crowns, hedges and bushes are leaves: each face shows its own
		// patch of one of four leaf textures.
		std::array<mrpt::opengl::CSetOfTexturedTriangles::Ptr, 4> leaves;
		for (size_t k = 0; k < leaves.size(); k++)
		{
			leaves[k] = mrpt::opengl::CSetOfTexturedTriangles::Create();
			leaves[k]->assignImage(toImage(leafTexture(int(k), world.seed)));
		}
		for (const Sphere& s : world.spheres)
		{
			if (s.material != Material::Foliage)
			{
				solids.sphere(s, rng);
				continue;
			}
			auto& set = *leaves[size_t(rng.integer(0, int(leaves.size()) - 1))];
			sphereFaces(s, [&](const TPoint3Df& a, const TPoint3Df& b, const TPoint3Df& c)
						{
							// The face's own 2D frame, metres; 4 m of texture (more
							// on a face too large for it), from a random corner.
							const mrpt::math::TVector3Df ab = b - a, ac = c - a;
							const float lab = ab.norm();
							const mrpt::math::TVector3Df e1 = ab * (1.f / lab);
							const float x = ac.x * e1.x + ac.y * e1.y + ac.z * e1.z;
							const float y = std::sqrt(std::max(0.f, ac.sqrNorm() - x * x));
							const float span = std::max({4.f, lab, std::abs(x), y});
							const float u0 = float(rng.uniform(0, 1 - std::max(lab, x) / span)) - std::min(0.f, x) / span;
							const float v0 = float(rng.uniform(0, 1 - y / span));
							TTriangle t(a, b, c);
							t.vertices[0].uv = {u0, v0};
							t.vertices[1].uv = {u0 + lab / span, v0};
							t.vertices[2].uv = {u0 + x / span, v0 + y / span};
							for (auto& v : t.vertices) v.setColor({255, 255, 255});
							set.insertTriangle(t);
						});
		}
		for (auto& set : leaves) world_root->insert(set);
	}

	void sky()
	{
		// A ring of panels far beyond the world, showing sky and clouds;
		// unlit, their colours are the time of day's.
		const double cx = (world.min_x + world.max_x) / 2, cy = (world.min_y + world.max_y) / 2;
		const double R = std::hypot(world.max_x - world.min_x, world.max_y - world.min_y) / 2 + 1500;
		const double top = R * std::tan(40 * M_PI / 180);
		auto set = mrpt::opengl::CSetOfTexturedTriangles::Create();
		set->assignImage(toImage(skyTexture(light, world.seed)));
		set->enableLight(false);
		// 64 panels; the strip wraps around four times (one copy would be
		// stretched too thin to show any cloud detail).
		const int n = 64, copies = 4;
		for (int k = 0; k < n; k++)
		{
			const double a0 = 2 * M_PI * k / n, a1 = 2 * M_PI * (k + 1) / n;
			const TPoint3Df p0(float(cx + R * std::cos(a0)), float(cy + R * std::sin(a0)), -60.f);
			const TPoint3Df p1(float(cx + R * std::cos(a1)), float(cy + R * std::sin(a1)), -60.f);
			// Facing inwards: anticlockwise seen from the centre.
			texturedQuad(*set, p1, p0, TPoint3Df(p0.x, p0.y, float(top)), TPoint3Df(p1.x, p1.y, float(top)),
						 float((k % (n / copies)) + 1) / (n / copies), float(k % (n / copies)) / (n / copies), 0, 1);
		}
		world_root->insert(set);
	}

	void renderAt(const mrpt::poses::CPose3D& camera_pose, cv::Mat& out)
	{
		auto& cam = fbo->getCamera(scene);
		cam.setProjectiveFromPinhole(render_camera);
		cam.set6DOFMode(true);
		// MRPT 2.5's shaders hold the model and view matrices, and the
		// world position of each vertex, at mediump: 16-bit floats on Mesa,
		// a step of 0.125 m at 128 - 256 m from the origin. The camera then
		// moved in 0.125 m jumps, and a left and right camera 0.24 m apart
		// were rendered one or two steps apart (stereo depths 0.93 or 1.86
		// times the truth). The world is drawn shifted by a whole number of
		// 2 m steps (exact in 16 bits up to 4 km) so that the camera stays
		// within a metre of the origin, where the step is under a millimetre.
		const double ox = 2 * std::round(camera_pose.x() / 2), oy = 2 * std::round(camera_pose.y() / 2),
					 oz = 2 * std::round(camera_pose.z() / 2);
		world_root->setPose(mrpt::poses::CPose3D(-ox, -oy, -oz, 0, 0, 0));
		mrpt::poses::CPose3D shifted = camera_pose;
		shifted.x(camera_pose.x() - ox);
		shifted.y(camera_pose.y() - oy);
		shifted.z(camera_pose.z() - oz);
		cam.setPose(shifted);
		mrpt::img::CImage img;
		fbo->render_RGB(scene, img);
		out = img.asCvMatRef()(cv::Rect(0, 0, int(camera.ncols), int(camera.nrows))).clone();
	}
};

mrpt::img::TCamera stereoIntrinsics(const StereoRigOptions& rig)
{
	mrpt::img::TCamera cam;
	cam.ncols = uint32_t(rig.width);
	cam.nrows = uint32_t(rig.height);
	const double f = (rig.width / 2.0) / std::tan(rig.horizontal_fov_deg * M_PI / 360.0);
	cam.setIntrinsicParamsFromValues(f, f, rig.width / 2.0, rig.height / 2.0);
	cam.dist.fill(0);
	return cam;
}

StereoRenderer::StereoRenderer(const World& world, const Daylight& light, const StereoRigOptions& rig)
	: m_impl(std::make_unique<Impl>(world, light, rig))
{
	m_impl->camera = stereoIntrinsics(rig);
	// MRPT 2.5's CFBORender reads the frame back with OpenGL's default 4-byte
	// row alignment into rows of 3 x width bytes, overrunning the image when
	// the width is not a multiple of 4 (1241 for KITTI). The frame buffer is
	// widened to the next multiple with the same intrinsics, and the image
	// cropped back: its pixels are the camera's.
	m_impl->render_camera = m_impl->camera;
	m_impl->render_camera.ncols = (m_impl->camera.ncols + 3) / 4 * 4;
	m_impl->fbo = std::make_unique<mrpt::opengl::CFBORender>(m_impl->render_camera.ncols, unsigned(rig.height));
	m_impl->build();
}

StereoRenderer::~StereoRenderer() = default;

mrpt::img::TCamera StereoRenderer::intrinsics() const { return m_impl->camera; }

mrpt::math::TPose3D StereoRenderer::leftCameraOnVehicle() const
{
	const auto& r = m_impl->rig;
	return {r.mount_x_m, r.mount_y_m, r.mount_z_m, -M_PI / 2, 0, -M_PI / 2};
}

mrpt::math::TPose3D StereoRenderer::rightCameraOnLeft() const { return {m_impl->rig.baseline_m, 0, 0, 0, 0, 0}; }

void StereoRenderer::renderRadiance(const mrpt::math::TPose3D& camera_pose_world, cv::Mat& image)
{
	m_impl->renderAt(mrpt::poses::CPose3D(camera_pose_world), image);
}

void StereoRenderer::addMarker(const mrpt::math::TPoint3D& c, double size_m, const Rgb& colour)
{
	const double h = size_m / 2;
	SolidMesh marker;
	marker.box(c.x, c.y, c.z - h, h, h, size_m, 0, colourOf(colour), colourOf(colour));
	// The side facing down is drawn too: a marker may be seen from below.
	marker.quad({float(c.x - h), float(c.y + h), float(c.z - h)}, {float(c.x + h), float(c.y + h), float(c.z - h)},
				{float(c.x + h), float(c.y - h), float(c.z - h)}, {float(c.x - h), float(c.y - h), float(c.z - h)}, colourOf(colour));
	marker.mesh->enableLight(false);
	m_impl->world_root->insert(marker.mesh);
}

void StereoRenderer::render(const mrpt::math::TPose3D& vehicle_pose, uint64_t noise_seed, cv::Mat& left, cv::Mat& right,
							const Primitives* transients)
{
	m_impl->showTransients(transients);
	const mrpt::poses::CPose3D vehicle(vehicle_pose);
	const mrpt::poses::CPose3D left_pose = vehicle + mrpt::poses::CPose3D(leftCameraOnVehicle());
	const mrpt::poses::CPose3D right_pose = left_pose + mrpt::poses::CPose3D(rightCameraOnLeft());
	m_impl->renderAt(left_pose, left);
	m_impl->renderAt(right_pose, right);
	const double brightening = autoExposure(left, m_impl->render_scale);
	recordImage(left, brightening, m_impl->render_scale, noise_seed * 2 + 1);
	recordImage(right, brightening, m_impl->render_scale, noise_seed * 2 + 2);
}

}  // namespace placerec::sim
