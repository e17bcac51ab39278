#pragma once
// The paths of this build that the tests need, defined in the generated fopid_build_paths.cpp
// (CMakeLists.txt): the tool the CLI tests run, the source and build trees, the C compiler that
// checks the exported header ("" if none was found), CMake, and the man pages' folder. In a
// generated source file rather than in compile definitions, so that two clones compile every
// test file to the same object (ccache hits) and only that one file differs.

namespace fopid::testing_support::build_paths {
extern const char* const kTuneBinary;
extern const char* const kSourceDir;
extern const char* const kBuildDir;
extern const char* const kCCompiler;
extern const char* const kCMakeCommand;
extern const char* const kManDir;  // "" when the man pages are not built
}  // namespace fopid::testing_support::build_paths

// The names the tests use.
#define FOPID_TUNE_BINARY (::fopid::testing_support::build_paths::kTuneBinary)
#define FOPID_SOURCE_DIR (::fopid::testing_support::build_paths::kSourceDir)
#define FOPID_BUILD_DIR (::fopid::testing_support::build_paths::kBuildDir)
#define FOPID_C_COMPILER (::fopid::testing_support::build_paths::kCCompiler)
#define FOPID_CMAKE_COMMAND (::fopid::testing_support::build_paths::kCMakeCommand)
#ifdef FOPID_HAVE_MAN_PAGES
#define FOPID_MAN_DIR (::fopid::testing_support::build_paths::kManDir)
#endif
