# The version header: <build>/generated/ibr/version.hpp from project(VERSION ...), so the
# tools' --version (tools/common/tool.hpp) and the installed package say the same version.
# Included after tools/ is added; installed as include/ibr/version.hpp (cmake/install.cmake).
configure_file(${CMAKE_CURRENT_LIST_DIR}/version.hpp.in
               ${PROJECT_BINARY_DIR}/generated/ibr/version.hpp @ONLY)
target_include_directories(ibr_tool INTERFACE ${PROJECT_BINARY_DIR}/generated)
