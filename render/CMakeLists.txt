hysim_add_module(render
  SOURCES mesh_view.cpp
  DEPENDS glfw OpenGL::GL glm::glm hysim::dep::stb)
