// simulation_none.cpp — the simulation in a build without MuJoCo (FTFORCE_WITH_MUJOCO=OFF):
// available() is false and every entry point throws SimulationError saying so.
// Room: simulation layer, stand-in. Touches nothing but simulation.hpp.
#include "ftforce/simulation.hpp"

namespace ftforce::sim {
namespace {
[[noreturn]] void unavailable() {
  throw SimulationError("this ftforce was built without MuJoCo (FTFORCE_WITH_MUJOCO=OFF): no simulation");
}
}  // namespace

bool available() noexcept { return false; }
std::string mjcf(const Chain&, const ForceTask&, const Cooperation&, const Settings&) { unavailable(); }
Outcome simulate(const Chain&, const ForceTask&, const Cooperation&, const SolverOptions&, const Settings&,
                 const RunOptions&) {
  unavailable();
}
Outcome simulate(const Scenario&, const RunOptions&) { unavailable(); }

}  // namespace ftforce::sim
