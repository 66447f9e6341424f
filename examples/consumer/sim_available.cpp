// examples/consumer/sim_available.cpp — find_package(ftforce COMPONENTS sim): a program links
// ftforce::sim (and through it MuJoCo) and asks whether the simulation is there (room: pkg).
#include <ftforce/simulation.hpp>

#include <cstdio>

int main() {
  std::printf("simulation available: %s\n", ftforce::sim::available() ? "yes" : "no");
  return 0;
}
