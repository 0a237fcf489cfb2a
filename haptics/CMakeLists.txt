hysim_add_module(haptics
  SOURCES device_spec.cpp
  DEPENDS hysim::dep::hidapi hysim::dep::libusb)
