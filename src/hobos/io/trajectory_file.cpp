#include "hobos/io/trajectory_file.h"

#include <iomanip>

#include "hobos/io/atomic_file.h"

namespace hobos::io {

void writeTumTrajectory(const std::filesystem::path& path,
                        const std::vector<std::pair<double, Transform>>& poses) {
  writeFileAtomically(path, [&](std::ostream& out) {
    out << "# timestamp tx ty tz qx qy qz qw\n" << std::fixed << std::setprecision(6);
    for (const auto& [time_s, T] : poses) {
      const Eigen::Quaterniond q(T.linear());
      const Vec3d t = T.translation();
      out << time_s << ' ' << t.x() << ' ' << t.y() << ' ' << t.z() << ' ' << q.x() << ' ' << q.y()
          << ' ' << q.z() << ' ' << q.w() << '\n';
    }
  });
}

}  // namespace hobos::io
