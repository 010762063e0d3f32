#pragma once
// What the H5MD fuzz targets ask of every input: it is read, or refused with
// one of the errors the project throws, carrying a message. Anything else (an
// exception of another type, an empty message) aborts, which libFuzzer
// reports as a crash with the input that caused it.
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

namespace shakebox::fuzz {

[[noreturn]] inline void failure(const char* target, const std::string& what,
                                 const std::string& detail) {
  std::fprintf(stderr, "%s: %s: %s\n", target, what.c_str(), detail.c_str());
  std::abort();
}

// Runs body(); an exception of one of the Refusals types with a message is a
// refusal, which is fine.
template <class... Refusals, class Body>
void expectReadOrRefused(const char* target, const char* stage, Body body) {
  try {
    body();
  } catch (const std::exception& e) {
    const bool refusal = ((dynamic_cast<const Refusals*>(&e) != nullptr) || ...);
    if (!refusal)
      failure(target, std::string("an exception that is not a refusal in ") + stage, e.what());
    if (std::string(e.what()).empty()) failure(target, "a refusal without a message", stage);
  } catch (...) {
    failure(target, "a non-std exception", stage);
  }
}

}  // namespace shakebox::fuzz
