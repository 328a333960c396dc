// LeakSanitizer suppressions of the bipedsim executable and the test programs, in effect only in
// a sanitized build. Why: Cairo's text drawing (the animation's labels) goes through fontconfig, which keeps its
// font caches for the life of the process by design; they are not our leaks. Everything else
// is still checked.
#if defined(__SANITIZE_ADDRESS__)
extern "C" const char* __lsan_default_suppressions() { return "leak:libfontconfig.so\n"; }
#endif
