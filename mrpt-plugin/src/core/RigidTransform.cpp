/* Multi-sensor place recognition (placerec). */
#include <mrpt/math/CMatrixFixed.h>
#include <mrpt/poses/CPose3D.h>
#include <placerec/core/RigidTransform.h>

namespace placerec
{
Eigen::Isometry3d toIsometry(const mrpt::math::TPose3D& p)
{
	const mrpt::poses::CPose3D c(p);
	Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
	T.linear() = c.getRotationMatrix().asEigen();
	T.translation() << c.x(), c.y(), c.z();
	return T;
}

mrpt::math::TPose3D toTPose(const Eigen::Isometry3d& T)
{
	mrpt::math::CMatrixDouble44 M;
	for (int r = 0; r < 4; r++)
		for (int c = 0; c < 4; c++) M(r, c) = T.matrix()(r, c);
	return mrpt::poses::CPose3D(M).asTPose();
}

}  // namespace placerec
