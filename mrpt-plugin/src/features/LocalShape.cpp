/* Multi-sensor place recognition (placerec). */
#include <placerec/features/LocalShape.h>

#include <Eigen/Eigenvalues>

namespace placerec
{
LocalShape localShapeOf(
	const std::vector<Eigen::Vector3f>& points, const std::vector<uint32_t>& neighbours, size_t min_neighbours,
	bool orient)
{
	LocalShape shape;
	if (neighbours.size() < std::max<size_t>(min_neighbours, 3)) return shape;
	// One pass, relative to the first neighbour (so the sums stay small at
	// 80 m range), in double precision.
	const Eigen::Vector3d origin = points[neighbours[0]].cast<double>();
	Eigen::Vector3d s = Eigen::Vector3d::Zero();
	Eigen::Matrix3d ss = Eigen::Matrix3d::Zero();
	for (uint32_t i : neighbours)
	{
		const Eigen::Vector3d d = points[i].cast<double>() - origin;
		s += d;
		ss.noalias() += d * d.transpose();
	}
	const double n = double(neighbours.size());
	const Eigen::Vector3d mean = s / n;
	const Eigen::Vector3d c = origin + mean;
	const Eigen::Matrix3d cov = ss / n - mean * mean.transpose();
	// Closed-form 3x3 solver: tens of thousands of neighbourhoods a scan.
	Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
	eig.computeDirect(cov);
	if (eig.info() != Eigen::Success) return shape;
	// Eigen sorts ascending; the frame wants lambda1 >= lambda2 >= lambda3.
	Eigen::Matrix3d axes;
	Eigen::Vector3d lambda;
	for (int k = 0; k < 3; k++)
	{
		axes.col(k) = eig.eigenvectors().col(2 - k);
		lambda[k] = std::max(0.0, eig.eigenvalues()[2 - k]);
	}
	for (int k = 0; orient && k < 2; k++)
	{
		double m3 = 0;
		for (uint32_t i : neighbours)
		{
			const double s = (points[i].cast<double>() - c).dot(axes.col(k));
			m3 += s * s * s;
		}
		if (m3 < 0) axes.col(k) = -axes.col(k);
	}
	axes.col(2) = axes.col(0).cross(axes.col(1));
	shape.axes = axes.cast<float>();
	shape.eigenvalues = lambda.cast<float>();
	shape.valid = lambda[0] > 0;
	return shape;
}

}  // namespace placerec
