#include "mesh/library_versions.hpp"

#include <CGAL/version.h>

namespace flexgrip::mesh {

std::vector<std::pair<std::string, std::string>> library_versions() { return {{"CGAL", CGAL_VERSION_STR}}; }

}  // namespace flexgrip::mesh
