// Fixture for module_dag_catches_violation: physics must not include render.
#pragma once
#include "render/mesh_view.hpp"
