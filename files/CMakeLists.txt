# Safe use of files by every command: identity of paths, write locks, and
# inputs read with limits and the stop flag (files/README.md).
add_library(shakebox_files STATIC identity.cpp input.cpp lock.cpp replace.cpp write_failure.cpp)
add_library(shakebox::files ALIAS shakebox_files)
target_include_directories(shakebox_files PUBLIC ${PROJECT_SOURCE_DIR})
shakebox_warnings(shakebox_files)
