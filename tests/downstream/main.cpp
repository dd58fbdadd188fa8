// Builds against the installed avatar package and checks a result against a closed form.
#include <avatar/avatar.h>

#include <cmath>
#include <iostream>

int main() {
  const avatar::AvatarPtr a = avatar::makeSphereAvatar(16.0);
  const double exact = 4.0 / 3.0 * M_PI * 8.0 * 8.0 * 8.0;
  const double err = std::abs(a->volume_vox3() / exact - 1.0);
  std::cout << "avatar " << avatar::version() << " sphere volume error " << err << "\n";
  return (avatar::version() == AVATAR_VERSION_STRING && err < 1e-3) ? 0 : 1;
}
