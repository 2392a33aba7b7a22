// Compiled into every executable of a sanitizer build (VISTF_SANITIZE): the CLI, the tests, the
// benchmarks. So `build/vistf ...` under ASan behaves the same in CTest and at a prompt.

// Mesa's lavapipe driver, the LLVM it JIT-compiles shaders with, and the Vulkan validation
// layers do not free everything when the device and instance are destroyed. A suppression
// applies when any frame of a leaked allocation's stack lies in the named module, so a leak of
// vistf's own (allocated by vistf code, with no driver frame on the stack) is still reported
// and fails its test.
extern "C" const char* __lsan_default_suppressions() {
    return "leak:libvulkan_lvp.so\n"
           "leak:libLLVM-15.so\n"
           "leak:libVkLayer_khronos_validation.so\n"
           // The viewer's window system: GLFW, Xlib and XCB keep per-display state to exit.
           "leak:libglfw.so\n"
           "leak:libX11.so\n"
           "leak:libxcb.so\n";
}

extern "C" const char* __asan_default_options() {
    return "detect_leaks=1:strict_string_checks=1:detect_stack_use_after_return=1:check_initialization_order=1";
}

extern "C" const char* __ubsan_default_options() { return "print_stacktrace=1:halt_on_error=1"; }

// dlclose does nothing, so the driver and layers that the Vulkan loader dlopen()s stay mapped
// until exit: LeakSanitizer can then name the module each leak comes from (otherwise every
// driver leak is "<unknown module>" and only a blanket detect_leaks=0 would silence them).
// A definition in the executable takes precedence over libc's.
extern "C" int dlclose(void*) { return 0; }
