// Counts every global operator new in the physics test binary (replaced in allocation_counter.cpp).
#pragma once

#include <cstddef>

namespace hysim::physics::testing {
std::size_t allocation_count();
}
