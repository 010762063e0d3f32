// CMake gives an object library its precompiled header only with a source
// to compile; this is it (tests/CMakeLists.txt, shakebox_test_pch).
