// Fixture for module_dag_catches_glfw_outside_render: only render may include GLFW.
#include <GLFW/glfw3.h>
