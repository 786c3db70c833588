// Sanitizer options compiled into every test executable of a sanitizer build (HCS_SANITIZE).
// Being in the binary, they hold for ctest, for gtest_discover_tests' listing run at build time
// and for a test started by hand alike, with no environment to remember. Every report is fatal:
// the compile flags add -fno-sanitize-recover=all for UBSan; these make ASan, LSan and TSan stop
// the process with exit code 1 at their first report.
//
// The suppression files (HCS_LSAN_SUPPRESSIONS, HCS_TSAN_SUPPRESSIONS, in this folder) name
// third-party libraries only, each with the reason; the project's own frames are never
// suppressed.
extern "C"
{
  __attribute__((visibility("default"), used)) const char* __asan_default_options()
  {
    // alloc_dealloc_mismatch=0: libgmsh 4.8 frees a new[] array with delete in
    // ClosureGen::getFaceClosurePrism (reached by gmsh::model::mesh::getElementProperties of a
    // prism); ASan has no suppression for this check, so it is off for the whole process. GCC's
    // -Wmismatched-new-delete (in -Wall, a project warning, zero warnings) covers the project.
    return "halt_on_error=1:detect_leaks=1:strict_string_checks=1:check_initialization_order=1:"
           "detect_stack_use_after_return=1:alloc_dealloc_mismatch=0";
  }

  __attribute__((visibility("default"), used)) const char* __ubsan_default_options()
  {
    return "halt_on_error=1:print_stacktrace=1";
  }

  __attribute__((visibility("default"), used)) const char* __lsan_default_options()
  {
    return "suppressions=" HCS_LSAN_SUPPRESSIONS ":print_suppressions=0";
  }

  __attribute__((visibility("default"), used)) const char* __tsan_default_options()
  {
    return "halt_on_error=1:second_deadlock_stack=1:suppressions=" HCS_TSAN_SUPPRESSIONS;
  }
}
