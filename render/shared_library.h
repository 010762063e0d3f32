#pragma once
// A system library opened when first needed (dlopen) instead of at program
// start. FFmpeg's libraries and OSMesa bring ~110 further libraries with them
// (codecs, network, LLVM); loading and relocating those on every start of
// shakebox cost more than a bad-input check or a short analysis does, while
// only `render` and `figures` draw. Handles stay open for the life of the
// process: the libraries keep global state and LeakSanitizer names them.
#include <string>

namespace shakebox::render {

class SharedLibrary {
 public:
  // `soname` as the dynamic loader finds it ("libOSMesa.so.8"); `package`
  // is the Debian package that provides it, named in the error. Throws
  // std::runtime_error with the loader's reason when it cannot be opened.
  SharedLibrary(const std::string& soname, const std::string& package);

  // The address of `name`; throws std::runtime_error naming the library and
  // the symbol when it has none.
  void* symbol(const char* name) const;

  // Fills a function pointer from the symbol of the same name.
  template <class Function>
  void bind(Function*& function, const char* name) const {
    function = reinterpret_cast<Function*>(symbol(name));
  }

  const std::string& soname() const { return soname_; }

 private:
  std::string soname_, package_;
  void* handle_ = nullptr;
};

}  // namespace shakebox::render
