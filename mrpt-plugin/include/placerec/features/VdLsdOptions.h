/* Multi-sensor place recognition (placerec). */
#pragma once

#include <placerec/config/OptionsBase.h>

namespace placerec
{
/** Variable-Dimensional Local Shape Descriptors of a lidar scan (Taati et
 * al.; the paper's section III-A). See VdLsdExtractor.h for the method. */
struct VdLsdOptions : public OptionsBase<VdLsdOptions>
{
	static constexpr const char* kSection = "vdlsd";

	/** Scans are first thinned to one point per voxel of this size (0: off),
	 * so the cost and the descriptors do not depend on the range-dependent
	 * density of a spinning lidar. */
	double voxel_size_m = 0.2;
	/** Every point's local shape (its principal component frame and
	 * eigenvalues: its saliency, and what it contributes to a neighbour's
	 * descriptor) comes from the points within this radius. */
	double shape_radius_m = 1.0;
	/** A salient point's descriptor histograms the neighbours within this
	 * radius (and its own frame comes from them). Wider than the shape radius:
	 * the context of a corner, not the corner alone, tells places apart (on
	 * simulated streets 3 m found the right place about four times as often
	 * as 1 m). */
	double support_radius_m = 3.0;
	/** Points with fewer neighbours have no local shape. */
	int min_neighbours = 8;
	/** The properties histogrammed, by name (VdLsdExtractor.h lists the 22),
	 * comma-separated; the paper's default is three positional and three
	 * dispersion properties. */
	std::string properties = "pos_x,pos_y,pos_z,disp_l2_l1,disp_l3_l1,disp_l3_l2";
	/** Bins per property: the descriptor has bins^properties entries. */
	int bins = 2;
	/** Verification's second descriptor of the same salient points,
	 * histogrammed from the same neighbours (empty: none). A bag of words
	 * wants a coarse descriptor that quantises to the same word from any
	 * viewpoint; matching two scans' points wants one that tells a point
	 * from its neighbours. Verification's putative matches are those of
	 * either descriptor (matchDescriptors): on rural revisits driven the
	 * other way the words' 64 bins paired too few true points, and in
	 * urban streets these 243 alone lost some the 64 found. */
	std::string verification_properties = "pos_xy,pos_z,disp_l2_l1,disp_l3_l1,disp_l3_l2";
	int verification_bins = 3;
	/** Saliency: a point is salient when its neighbourhood is not planar,
	 * lambda3 / lambda2 >= this (planes and the ground give ~0). */
	double min_saliency = 0.08;
	/** Non-maximum suppression: a salient point must have the highest
	 * saliency within this radius. */
	double nms_radius_m = 0.5;
	/** At most this many salient points a scan, the most salient first. */
	int max_points = 1500;

	template <class V>
	void visitFields(V& v)
	{
		v.real("voxel_size_m", voxel_size_m, 0.0, 10.0, "metres, 0: off");
		v.real("shape_radius_m", shape_radius_m, 0.05, 20.0, "metres");
		v.real("support_radius_m", support_radius_m, 0.05, 20.0, "metres");
		v.integer("min_neighbours", min_neighbours, 3, 100000, "points");
		v.text("properties", properties, "comma-separated property names");
		v.integer("bins", bins, 1, 16, "bins per property");
		v.text("verification_properties", verification_properties,
			   "comma-separated property names (empty: the words' descriptor)");
		v.integer("verification_bins", verification_bins, 1, 16, "bins per property");
		v.real("min_saliency", min_saliency, 0.0, 1.0, "lambda3 / lambda2");
		v.real("nms_radius_m", nms_radius_m, 0.0, 20.0, "metres");
		v.integer("max_points", max_points, 1, 1000000, "salient points a scan");
	}
};

}  // namespace placerec
