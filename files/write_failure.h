#pragma once
// Why a write failed, in one line: a full disk said as such, instead of a
// library's stack of diagnostics.
#include <string>

namespace shakebox::files {

// True when the file system holding `path` has no space left for us.
bool diskFull(const std::string& path);

// "<path>: <what>: the disk is full (No space left on device)" when the last
// write failed for want of space (errno, or none left on the path's file
// system); else "<path>: <what> (<errno's text>)". Read errno first thing.
std::string failedWrite(const std::string& path, const std::string& what);

}  // namespace shakebox::files
