# Every .cpp in this folder belongs to the module; DEPENDS is its declared edge set in the DAG.
file(GLOB haptics_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
hysim_add_module(haptics
  SOURCES ${haptics_sources}
  DEPENDS base hysim::dep::hidapi hysim::dep::libusb tomlplusplus::tomlplusplus Threads::Threads)
# The shipped profiles (haptics/profiles/*.toml); $HYSIM_PROFILE_DIR overrides at run time.
target_compile_definitions(hysim_haptics PRIVATE HYSIM_HAPTICS_PROFILE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/profiles")
