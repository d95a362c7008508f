# Cross toolchain for 64-bit Arm Linux targets: Debian's aarch64-linux-gnu cross compilers and the
# arm64 multiarch -dev packages (tools/setup installs both). Tests run under qemu-user.
#   cmake --preset aarch64        (or -DCMAKE_TOOLCHAIN_FILE=platform/cmake/aarch64-linux-gnu.cmake)
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)
set(CMAKE_LIBRARY_ARCHITECTURE aarch64-linux-gnu)

set(CMAKE_C_COMPILER aarch64-linux-gnu-gcc)
set(CMAKE_CXX_COMPILER aarch64-linux-gnu-g++)

# Multiarch: the arm64 libraries live beside the host's under /usr/lib/aarch64-linux-gnu, and
# the arch-independent headers and CMake packages (Eigen, CLI11, nlohmann-json) under /usr.
# Programs (idlc, pkg-config) are the host's.
set(CMAKE_FIND_ROOT_PATH /usr/aarch64-linux-gnu)
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY BOTH)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE BOTH)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE BOTH)
# pkg-config reads the arm64 .pc files (and matio's, aarch64-pkgconfig/matio.pc), not the host's.
string(JOIN ":" midaas_pkg_config_dirs "${CMAKE_CURRENT_LIST_DIR}/aarch64-pkgconfig"
       /usr/lib/aarch64-linux-gnu/pkgconfig /usr/share/pkgconfig)
set(ENV{PKG_CONFIG_LIBDIR} "${midaas_pkg_config_dirs}")

# qemu-user runs the test binaries (and gtest discovery) on the build host; the arm64 loader and
# libraries are the multiarch ones (libc6:arm64, pulled in by the -dev:arm64 packages).
find_program(MIDAAS_QEMU_AARCH64 NAMES qemu-aarch64 qemu-aarch64-static REQUIRED)
set(CMAKE_CROSSCOMPILING_EMULATOR "${MIDAAS_QEMU_AARCH64}")
