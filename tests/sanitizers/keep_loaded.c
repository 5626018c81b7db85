// LD_PRELOAD shim for scripts/sanitize.sh: dlclose() keeps the library mapped.
// The Vulkan loader unloads the driver (lavapipe, with LLVM) and the validation
// layer in vkDestroyInstance; LeakSanitizer runs later, at exit, and can then
// name no module for their frames, so tests/sanitizers/lsan.supp cannot match
// them. Newer loaders do this themselves with
// VK_LOADER_DISABLE_DYNAMIC_LIBRARY_UNLOADING=1 (Debian 12's 1.3.239 does not).
int dlclose(void* handle);

int dlclose(void* handle) {
  (void)handle;
  return 0;
}
