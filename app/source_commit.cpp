#include "app/cache_key.hpp"
#include "app/git_commit.hpp"

namespace flexgrip::app {

const char* source_commit() { return FLEXGRIP_COMMIT; }

}  // namespace flexgrip::app
