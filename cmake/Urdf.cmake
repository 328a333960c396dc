# URDF import/export (src/model/urdf.cpp): urdfdom reads the robot description; tinyxml (which
# urdfdom itself parses with) gives the line of each element for messages and reads bipedsim's
# <bipedsim> extension; console_bridge carries urdfdom's error messages. Debian ships pkg-config
# files for all three (liburdfdom-dev), no CMake package.
pkg_check_modules(URDFDOM REQUIRED IMPORTED_TARGET urdfdom tinyxml console_bridge)
target_link_libraries(bipedsim_lib PRIVATE PkgConfig::URDFDOM)
