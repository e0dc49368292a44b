cmake_minimum_required(VERSION 3.25)
project(sortcheck VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(SORTCHECK_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" ON)
option(SORTCHECK_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SORTCHECK_BUILD_TESTS "Build the GoogleTest suites" ON)
option(SORTCHECK_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(SORTCHECK_FUZZ "Build the libFuzzer targets of tests/fuzz (clang only)" OFF)

add_compile_options(-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion
  -Wno-missing-field-initializers)  # designated initializers leave the rest defaulted
if(SORTCHECK_WARNINGS_AS_ERRORS)
  add_compile_options(-Werror)
endif()
if(SORTCHECK_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    # GCC marks an AddressSanitizer build with __SANITIZE_ADDRESS__, which the tests read
    # (an address-space limit cannot apply under ASan's shadow memory; the Release-only
    # sweep); clang 14 has only __has_feature(address_sanitizer). libstdc++ reads either.
    add_compile_definitions(__SANITIZE_ADDRESS__=1)
  endif()
endif()
if(SORTCHECK_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "SORTCHECK_FUZZ needs clang (libFuzzer): configure with CXX=clang++-14")
  endif()
  # Everything instrumented for the fuzzers' coverage and sanitized; tests/fuzz links libFuzzer.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
    -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(fmt REQUIRED)
find_package(Boost 1.74 REQUIRED)  # Boost.Graph is header-only
if(SORTCHECK_FUZZ)
  # toml++ header-only, compiled here: the fuzzers then see (and sanitize) the TOML parser,
  # which the packaged shared library hides. Its own asserts off, as in that library (built
  # with NDEBUG by GCC, where they assume nothing); the fuzz build keeps ours.
  add_library(tomlplusplus::tomlplusplus INTERFACE IMPORTED)
  target_compile_definitions(tomlplusplus::tomlplusplus INTERFACE TOML_HEADER_ONLY=1)
  target_compile_options(tomlplusplus::tomlplusplus INTERFACE
    "-DTOML_ASSERT(expr)=static_cast<void>(0)")  # Function-like: not a compile definition.
else()
  find_package(tomlplusplus REQUIRED)
endif()
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
# xxHash (libxxhash-dev), the checkpoints' checksum (checker/checkpoint.cpp). Debian ships no
# CMake package for it: the same imported target is made by cmake/sortcheckConfig.cmake.in.
find_path(SORTCHECK_XXHASH_INCLUDE_DIR xxhash.h REQUIRED)
find_library(SORTCHECK_XXHASH_LIBRARY xxhash REQUIRED)
add_library(xxhash::xxhash UNKNOWN IMPORTED)
set_target_properties(xxhash::xxhash PROPERTIES IMPORTED_LOCATION ${SORTCHECK_XXHASH_LIBRARY}
  INTERFACE_INCLUDE_DIRECTORIES ${SORTCHECK_XXHASH_INCLUDE_DIR})
# cpp-httplib (libcpp-httplib-dev), the server of `sortcheck explore` (cli/explore.cpp). Debian
# ships its header and a shared library built with TLS, zlib and Brotli support, so the
# header is read with the same definitions as the library was built with (its pkg-config
# Cflags); no CMake package either, so the imported target is made here.
find_path(SORTCHECK_HTTPLIB_INCLUDE_DIR httplib.h)
find_library(SORTCHECK_HTTPLIB_LIBRARY cpp-httplib)
if(NOT SORTCHECK_HTTPLIB_INCLUDE_DIR OR NOT SORTCHECK_HTTPLIB_LIBRARY)
  message(FATAL_ERROR "cpp-httplib not found (httplib.h: ${SORTCHECK_HTTPLIB_INCLUDE_DIR}, "
    "library: ${SORTCHECK_HTTPLIB_LIBRARY}): install libcpp-httplib-dev "
    "(scripts/install-deps.sh); `sortcheck explore` serves its pages with it")
endif()
find_package(Threads REQUIRED)
add_library(cpp-httplib::cpp-httplib UNKNOWN IMPORTED)
set_target_properties(cpp-httplib::cpp-httplib PROPERTIES
  IMPORTED_LOCATION ${SORTCHECK_HTTPLIB_LIBRARY}
  INTERFACE_INCLUDE_DIRECTORIES ${SORTCHECK_HTTPLIB_INCLUDE_DIR}
  INTERFACE_COMPILE_DEFINITIONS
    "CPPHTTPLIB_OPENSSL_SUPPORT;CPPHTTPLIB_ZLIB_SUPPORT;CPPHTTPLIB_BROTLI_SUPPORT"
  INTERFACE_LINK_LIBRARIES Threads::Threads)
# The distributed search, sortcheck-mpi (docs/distributed.md), is built only where MPI is
# found; nothing else needs it.
find_package(MPI COMPONENTS CXX)
if(NOT MPI_CXX_FOUND)
  message(STATUS "MPI (C++) not found: sortcheck-mpi is not built (docs/distributed.md)")
endif()

include(GNUInstallDirs)
# One library per folder (style.md "The shape"): the source root on its include path while
# building, include/sortcheck (and include) once installed, exported as sortcheck::NAME.
function(sortcheck_library name)
  add_library(sortcheck_${name} STATIC ${ARGN})
  target_include_directories(sortcheck_${name} PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/sortcheck>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  set_target_properties(sortcheck_${name} PROPERTIES EXPORT_NAME ${name})
endfunction()
add_subdirectory(checker)
add_subdirectory(model)
add_subdirectory(properties)
add_subdirectory(config)
add_subdirectory(cli)

# `cmake --install`: the binary, the libraries, every header under include/sortcheck/, the
# two entry headers <sortcheck/api.hpp> and <sortcheck/testing.hpp>, and a CMake package
# (find_package(sortcheck CONFIG)). docs/api.md.
include(CMakePackageConfigHelpers)
install(TARGETS sortcheck RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
if(TARGET sortcheck-mpi)
  install(TARGETS sortcheck-mpi RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
install(TARGETS sortcheck_checker sortcheck_model sortcheck_properties sortcheck_config
  sortcheck_cli
  EXPORT sortcheckTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
foreach(dir checker model properties config cli)
  install(DIRECTORY ${dir}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/sortcheck/${dir}
    FILES_MATCHING PATTERN "*.hpp")
endforeach()
install(FILES cli/api.hpp cli/testing.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/sortcheck)
install(EXPORT sortcheckTargets NAMESPACE sortcheck::
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/sortcheck)
configure_package_config_file(cmake/sortcheckConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/sortcheckConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/sortcheck)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/sortcheckConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/sortcheckConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/sortcheckConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/sortcheck)
# The man pages and the bash completion the binary writes from its parsers (cli/CMakeLists.txt).
install(FILES ${CMAKE_BINARY_DIR}/sortcheck.1.gz DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
if(TARGET sortcheck-mpi)
  install(FILES ${CMAKE_BINARY_DIR}/sortcheck-mpi.1.gz DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
endif()
install(FILES ${CMAKE_BINARY_DIR}/sortcheck.bash-completion
  DESTINATION ${CMAKE_INSTALL_DATADIR}/bash-completion/completions RENAME sortcheck)

# `cpack -G DEB` (README "Packages"): one .deb of everything installed above, under /usr.
# The binaries' libraries are found by dpkg-shlibdeps; the CMake package's own dependencies,
# the -dev packages its headers include, are suggested.
set(SORTCHECK_PACKAGE_MAINTAINER "sortcheck maintainers <maintainers@sortcheck.invalid>"
  CACHE STRING "The .deb's Maintainer field")
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME sortcheck)
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
  "explicit-state model checker for Lin & Hsu's object-sorting protocol")
set(CPACK_PACKAGE_DESCRIPTION "sortcheck explores every reachable state of a small scenario of the multi-robot object-sorting protocol and either says the checked properties hold or prints the shortest counterexample as a trace to replay. The package holds the sortcheck binary (and sortcheck-mpi where built), their man pages, the bash completion, and the C++ API as a CMake package (find_package(sortcheck CONFIG)).")
set(CPACK_PACKAGE_CONTACT ${SORTCHECK_PACKAGE_MAINTAINER})
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_SUGGESTS "libfmt-dev, libboost-dev, libtomlplusplus-dev, \
nlohmann-json3-dev, libcli11-dev, libxxhash-dev, graphviz")
include(CPack)

if(SORTCHECK_BUILD_TESTS AND EXISTS ${PROJECT_SOURCE_DIR}/tests/CMakeLists.txt)
  find_package(GTest REQUIRED)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SORTCHECK_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
if(SORTCHECK_BUILD_BENCH AND EXISTS ${PROJECT_SOURCE_DIR}/bench/CMakeLists.txt)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
