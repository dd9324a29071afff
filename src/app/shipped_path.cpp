#include "commands.hpp"

namespace ctxsar::app {

std::filesystem::path shippedPath(const std::string& rel) {
  if (std::filesystem::exists(rel)) return rel;
#ifdef CTXSAR_APP_SOURCE_DIR
  const std::filesystem::path in_tree = std::filesystem::path(CTXSAR_APP_SOURCE_DIR) / rel;
  if (std::filesystem::exists(in_tree)) return in_tree;
#endif
  return rel;
}

}  // namespace ctxsar::app
