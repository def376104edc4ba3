// Umbrella header of stride::qp.
#pragma once

#include "stride/qp/problem_file.hpp"
#include "stride/qp/solver.hpp"
#include "stride/qp/types.hpp"
