/* Multi-sensor place recognition (placerec). */
#include <mrpt/core/format.h>
#include <mrpt/math/CQuaternion.h>
#include <mrpt/poses/CPose3D.h>
#include <mrpt/poses/CPose3DQuat.h>
#include <placerec/io/AtomicFile.h>
#include <placerec/io/InputError.h>
#include <placerec/io/TumFile.h>

#include <cmath>
#include <fstream>
#include <sstream>

namespace placerec
{
Trajectory readTumTrajectory(const std::string& path)
{
	std::ifstream f(path);
	if (!f) throw InputError(path, "cannot open the TUM trajectory file");
	Trajectory out;
	std::string line;
	for (int line_no = 1; std::getline(f, line); line_no++)
	{
		const auto first = line.find_first_not_of(" \t\r");
		if (first == std::string::npos || line[first] == '#') continue;
		std::istringstream ss(line);
		double t, x, y, z, qx, qy, qz, qw;
		std::string extra;
		if (!(ss >> t >> x >> y >> z >> qx >> qy >> qz >> qw) || (ss >> extra))
			throw InputError(
				path, mrpt::format(
						  "line %d: expected 'timestamp x y z qx qy qz qw'",
						  line_no));
		const double n = std::sqrt(qx * qx + qy * qy + qz * qz + qw * qw);
		if (std::abs(n - 1.0) > 1e-3)
			throw InputError(
				path, mrpt::format(
						  "line %d: quaternion norm %.6f is not 1", line_no, n));
		const mrpt::math::CQuaternionDouble q(qw / n, qx / n, qy / n, qz / n);
		const mrpt::poses::CPose3DQuat pq(x, y, z, q);
		try
		{
			out.append(t, mrpt::poses::CPose3D(pq).asTPose());
		}
		catch (const std::invalid_argument&)
		{
			throw InputError(
				path, mrpt::format("line %d: timestamp goes back", line_no));
		}
	}
	return out;
}

void writeTumTrajectory(const std::string& path, const Trajectory& trajectory)
{
	writeTextFileAtomically(path, [&](std::ostream& o) {
		o << "# timestamp x y z qx qy qz qw\n";
		for (const auto& p : trajectory.poses())
		{
			const mrpt::poses::CPose3DQuat q{mrpt::poses::CPose3D(p.pose)};
			o << mrpt::format(
				"%.9f %.6f %.6f %.6f %.9f %.9f %.9f %.9f\n", p.timestamp_s,
				q.x(), q.y(), q.z(), q.quat().x(), q.quat().y(), q.quat().z(),
				q.quat().r());
		}
	});
}

}  // namespace placerec
