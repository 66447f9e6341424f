// examples/consumer/plugin_host.cpp — loads a controller plugin as a plugin loader does
// (dlopen, RTLD_LOCAL) and calls its entry point (room: pkg; tests/consumer.cmake runs it on
// both plugins). Prints the Solver's status, 0 (ok) for the paper's Case II.
#include <dlfcn.h>

#include <cstdio>

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "plugin_host: error: usage: plugin_host PLUGIN.so\n");
    return 2;
  }
  void* plugin = dlopen(argv[1], RTLD_NOW | RTLD_LOCAL);
  if (plugin == nullptr) {
    std::fprintf(stderr, "plugin_host: error: %s\n", dlerror());
    return 1;
  }
  using Entry = int (*)();
  const auto entry = reinterpret_cast<Entry>(dlsym(plugin, "ftforce_consumer_plugin_solve"));
  if (entry == nullptr) {
    std::fprintf(stderr, "plugin_host: error: %s\n", dlerror());
    return 1;
  }
  std::printf("plugin status: %d\n", entry());
  dlclose(plugin);
  return 0;
}
