#include "avatar/version.h"

namespace avatar {

std::string version() { return AVATAR_VERSION_STRING; }

}  // namespace avatar
