// src/workers_alive.hpp — how many worker threads of ftforce::start_workers are running (a
// private helper of the library, not installed). The Solver asks it before it sets Eigen's
// process-wide heap guard: the guard is one flag for all threads, so it is set only while no
// worker runs (FTFORCE_EIGEN_NO_MALLOC builds; the heap-counting tests cover parallel solves).
#pragma once

#ifndef FTFORCE_PRIVATE
#define FTFORCE_PRIVATE __attribute__((visibility("hidden")))  // as src/suggest.hpp
#endif

namespace ftforce {

[[nodiscard]] FTFORCE_PRIVATE int workers_alive() noexcept;

}  // namespace ftforce
