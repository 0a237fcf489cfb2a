# Every .cpp in this folder belongs to the module; DEPENDS is its declared edge set in the DAG.
file(GLOB haptics_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
hysim_add_module(haptics
  SOURCES ${haptics_sources}
  DEPENDS hysim::dep::hidapi hysim::dep::libusb tomlplusplus::tomlplusplus Threads::Threads)
