# Benchmarks. Open3D is only a baseline to compare against: linked here when found,
# never by the library.
