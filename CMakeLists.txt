cmake_minimum_required(VERSION 3.22)
project(panopose VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(PANOPOSE_BUILD_GUI "Build the ImGui/GLFW/OpenGL user interface" ON)
option(PANOPOSE_BUILD_TESTS "Build the GoogleTest suite" ON)
option(PANOPOSE_BUILD_BENCH "Build benchmarks" ON)
option(PANOPOSE_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(PANOPOSE_CCACHE "Compile through ccache when it is installed" ON)

if(PANOPOSE_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  find_program(PANOPOSE_CCACHE_PROGRAM ccache)
  if(PANOPOSE_CCACHE_PROGRAM)
    set(CMAKE_C_COMPILER_LAUNCHER ${PANOPOSE_CCACHE_PROGRAM})
    set(CMAKE_CXX_COMPILER_LAUNCHER ${PANOPOSE_CCACHE_PROGRAM})
  endif()
endif()

if(PANOPOSE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  # Under ASan, Eigen stops trusting glibc's 16-byte malloc alignment and switches to
  # its own aligned allocator; Debian's libceres (built without ASan) allocates with
  # plain malloc, so a matrix allocated in Ceres and freed in our code (e.g.
  # GradientChecker::ProbeResults) would be freed the wrong way. Keep the ABI of the
  # installed libraries.
  add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)
  add_link_options(-fsanitize=address,undefined)
endif()
add_compile_options(-Wall -Wextra -Wno-unused-parameter)

find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs videoio calib3d dnn)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Ceres REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)

# Where panopose keeps generated data (demo scene, converted models): outside the source tree.
set(PANOPOSE_SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR})

add_subdirectory(engine)
if(PANOPOSE_BUILD_GUI)
  add_subdirectory(third_party)
  add_subdirectory(ui)
endif()
add_subdirectory(app)

if(PANOPOSE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
