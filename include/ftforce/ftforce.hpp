// ftforce/ftforce.hpp — everything a user of the library needs, in one include.
#pragma once

#include "ftforce/bundled.hpp"
#include "ftforce/chain.hpp"
#include "ftforce/fault.hpp"
#include "ftforce/ik.hpp"
#include "ftforce/kinematics.hpp"
#include "ftforce/robots.hpp"
#include "ftforce/solver.hpp"
#include "ftforce/task.hpp"
#include "ftforce/urdf.hpp"
#include "ftforce/version.hpp"
