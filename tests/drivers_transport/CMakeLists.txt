# Transport-layer logic without hardware: device table, udev strings, diagnoses, the udev
# rules file, DeviceSession and HotplugManager through an in-test fake transport (and the
# Watchman receivers' background config reads replayed from their real control captures).
file(GLOB PROPRIO_TRANSPORT_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
proprio_add_gtest(NAME test_drivers_transport SOURCES ${PROPRIO_TRANSPORT_TEST_SOURCES}
  LIBS proprio::drivers proprio_test_support PkgConfig::LIBUSB nlohmann_json::nlohmann_json)
