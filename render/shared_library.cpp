#include "render/shared_library.h"

#include <dlfcn.h>

#include <stdexcept>

namespace shakebox::render {

SharedLibrary::SharedLibrary(const std::string& soname, const std::string& package)
    : soname_(soname), package_(package) {
  handle_ = dlopen(soname.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (handle_ == nullptr) {
    const char* why = dlerror();
    throw std::runtime_error("cannot load " + soname + " (Debian package " + package +
                             "; scripts/setup installs it): " + (why ? why : "unknown reason"));
  }
}

void* SharedLibrary::symbol(const char* name) const {
  dlerror();
  void* address = dlsym(handle_, name);
  if (address == nullptr) {
    const char* why = dlerror();
    throw std::runtime_error(soname_ + " (" + package_ + ") has no symbol " + name +
                             (why ? std::string(": ") + why : std::string()));
  }
  return address;
}

}  // namespace shakebox::render
