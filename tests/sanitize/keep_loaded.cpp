// Preloaded into the viewer under ./run test --sanitize: dlclose leaves every library mapped, so LeakSanitizer's
// report at exit names the driver or layer library that made an allocation instead of "<unknown module>" (the
// Vulkan loader and GLFW close their libraries before the process ends), and cmake/lsan.supp can suppress it by name.
extern "C" int dlclose(void*) { return 0; }
